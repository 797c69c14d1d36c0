#!/bin/sh
# Draws the plots the manual shows (docs/images/*.png) from the shipped
# problems: run from the repository root after a build, with gnuplot
# installed. Each image's page names the command that drew it.
set -eu
STING=${STING:-build/sting}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/images

# draw IMAGE PLOT ARGS...: runs `sting ARGS... --plot DIR` and keeps DIR/PLOT
# as docs/images/IMAGE.
draw() {
  image=$1 plot=$2
  shift 2
  "$STING" "$@" --plot "$work/$image" > /dev/null
  cp "$work/$image/$plot" "docs/images/$image"
}

draw static_stress.png static_stress.png static problems/hirt_composite.json
draw mode_shapes.png mode_shapes.png modes problems/hirt_composite.json
draw divergence_z.png divergence_z.png divergence problems/hirt_composite.json
draw aeroelastic_damping.png aeroelastic_damping.png aeroelastic problems/hirt_composite.json
draw simulate_theta_1.png theta_1.png simulate problems/hirt_composite.json
draw optimum_radius.png optimum_radius.png optimize problems/hirt_sizing.json
draw identify_theta_1.png identify_run1_theta_1.png identify problems/tunnel_f_identify.json
draw weibull.png weibull.png weibull problems/carbide_flexure_illustrative.csv --unit ksi \
  --specimen rect-3pt --outer-span "30 mm" --width "5 mm" --depth "5 mm"
draw study_fig4.png modes_reference_frequencies_hz_0__vs__masses_0_weight.png \
  study examples/fig4_materials.study.json --out "$work/fig4" --quiet
