// libFuzzer target: arbitrary bytes as a CSV trace. Bad input must end in
// InputError; a table with two columns becomes a time history (when its
// times increase) and a two-term Fourier fit, which may only refuse with
// std::invalid_argument; every value must be finite.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sting/core/errors.h"
#include "sting/io/csv_reader.h"
#include "sting/model/history.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sting;
  const std::string text(reinterpret_cast<const char*>(data), size);
  CsvTable table;
  try {
    table = ParseCsvText(text, "fuzz.csv");
  } catch (const InputError&) {
    return 0;
  }
  if (table.columns.size() < 2) return 0;
  const auto& t = table.columns[0];
  const auto& y = table.columns[1];
  try {
    const TimeHistory h = TimeHistory::Table(t, y, Interpolation::kMonotoneCubic);
    const HistorySample s = h.At(0.5 * (t.front() + t.back()));
    if (!std::isfinite(s.value)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  try {
    const double span = t.back() - t.front();
    const TimeHistory f = FitFourier(t, y, 2, 2.0 * span);
    if (!std::isfinite(f.fit()->rms)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
