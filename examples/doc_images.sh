#!/bin/sh
# Draws the plots the manual shows (docs/images/*.png) from the shipped
# problems: run from the repository root after a build, with gnuplot
# installed. Each image's page names the command that drew it.
set -eu
STING=${STING:-build/sting}
out=docs/images
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
"$STING" static problems/hirt_composite.json --plot "$work/static" > /dev/null
cp "$work/static/static_stress.png" "$out/static_stress.png"
"$STING" modes problems/hirt_composite.json --plot "$work/modes" > /dev/null
cp "$work/modes/mode_shapes.png" "$out/mode_shapes.png"
"$STING" divergence problems/hirt_composite.json --plot "$work/divergence" > /dev/null
cp "$work/divergence/divergence_z.png" "$out/divergence_z.png"
"$STING" aeroelastic problems/hirt_composite.json --plot "$work/aeroelastic" > /dev/null
cp "$work/aeroelastic/aeroelastic_damping.png" "$out/aeroelastic_damping.png"
"$STING" simulate problems/hirt_composite.json --plot "$work/simulate" > /dev/null
cp "$work/simulate/theta_1.png" "$out/simulate_theta_1.png"
"$STING" optimize problems/hirt_sizing.json --plot "$work/optimize" > /dev/null
cp "$work/optimize/optimum_radius.png" "$out/optimum_radius.png"
"$STING" identify problems/tunnel_f_identify.json --plot "$work/identify" > /dev/null
cp "$work/identify/identify_run1_theta_1.png" "$out/identify_theta_1.png"
"$STING" weibull problems/carbide_flexure_illustrative.csv --unit ksi --specimen rect-3pt \
  --outer-span "30 mm" --width "5 mm" --depth "5 mm" --plot "$work/weibull" > /dev/null
cp "$work/weibull/weibull.png" "$out/weibull.png"
"$STING" study examples/fig4_materials.study.json --out "$work/fig4" --plot "$work/fig4/plots" --quiet
cp "$work/fig4/plots/modes_reference_frequencies_hz_0__vs__masses_0_weight.png" "$out/study_fig4.png"
