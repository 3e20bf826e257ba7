#include "spectrum/named_spectra.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <functional>
#include <map>
#include <mutex>

#include "spectrum/data/cie_tables.h"
#include "spectrum/data/lamp_tables.h"
#include "spectrum/data/optical_constants.h"
#include "spectrum/spectrum_io.h"
#include "util/error.h"

namespace prism {
namespace {

Spectrum from_table(const data::RegularTable& t) {
  return Spectrum::tabulated(t.lambda_start, t.lambda_step, {t.values.begin(), t.values.end()});
}

Spectrum from_table(const data::IrregularTable& t) {
  return Spectrum::piecewise_linear({t.lambda_nm.begin(), t.lambda_nm.end()}, {t.values.begin(), t.values.end()},
                                    Extrapolation::clamp);
}

Spectrum from_sellmeier(const data::SellmeierCoefficients& g) {
  spectra::Sellmeier s;
  for (int i = 0; i < 3; ++i) s.B[i] = g.B[i], s.C[i] = g.C[i];
  return Spectrum(s);
}

// Low-pressure sodium: almost all of its visible output is the Na I D doublet; the
// wavelengths are NIST ASD's (air), the relative powers an approximation for a lamp whose
// self-absorption nearly evens the doublet's 2:1 ratio. No continuum.
Spectrum low_pressure_sodium() {
  return Spectrum::line_spectrum({
      {588.995f, 1.0f},   {589.592f, 0.9f},                         // D2, D1
      {568.263f, 0.004f}, {568.819f, 0.008f},                      // 3d → 3p
      {615.423f, 0.002f}, {616.075f, 0.004f},                      // 5s → 3p
      {497.854f, 0.001f}, {498.281f, 0.002f},                      // 4d → 3p
      {818.326f, 0.06f},  {819.482f, 0.12f},                       // 3d → 3p (near IR)
  });
}

using Registry = std::map<std::string, std::function<Spectrum()>, std::less<>>;

const Registry& registry() {
  static const Registry r = [] {
    Registry m;
    m["stdillum-A"] = [] {
      // CIE 015:2018 Eq. 1: S_A(λ) = 100 (560/λ)⁵ (e^{c₂/(2848·560)} − 1)/(e^{c₂/(2848 λ)} − 1), c₂ = 1.435e7 nm·K.
      std::vector<float> v;
      for (int l = 300; l <= 830; ++l) {
        const double c2 = 1.435e7, t = 2848.0;
        v.push_back(float(100.0 * std::pow(560.0 / l, 5) * std::expm1(c2 / (t * 560.0)) / std::expm1(c2 / (t * l))));
      }
      return Spectrum::tabulated(300.0f, 1.0f, std::move(v));
    };
    m["stdillum-D50"] = [] { return from_table(data::cie_d50); };
    m["stdillum-D65"] = [] { return from_table(data::cie_d65); };
    m["stdillum-E"] = [] { return Spectrum::constant(1.0f); };
    for (int i = 0; i < 12; ++i)
      m[fmt::format("stdillum-F{}", i + 1)] = [i] { return from_table(data::cie_f[std::size_t(i)]); };
    for (int i = 0; i < int(data::cie_led_b.size()); ++i)
      m[fmt::format("lamp-led-B{}", i + 1)] = [i] { return from_table(data::cie_led_b[std::size_t(i)]); };
    m["lamp-sodium-lp"] = low_pressure_sodium;
    m["lamp-sodium-hp"] = [] { return from_table(data::cie_hp1); };  // CIE HP1
    const std::pair<const char*, const data::SellmeierCoefficients*> glasses[] = {
        {"glass-BK7", &data::glass_bk7},   {"glass-BAF10", &data::glass_baf10}, {"glass-FK51A", &data::glass_fk51a},
        {"glass-LASF9", &data::glass_lasf9}, {"glass-SF5", &data::glass_sf5},   {"glass-SF10", &data::glass_sf10},
        {"glass-SF11", &data::glass_sf11}, {"glass-fused-silica", &data::glass_fused_silica}};
    // (No structured bindings captured in lambdas: clang before 16 rejects them.)
    for (const auto& glass : glasses) {
      const data::SellmeierCoefficients* g = glass.second;
      m[glass.first] = [g] { return from_sellmeier(*g); };
    }
    const std::pair<const char*, const data::ComplexIndexTable*> metals[] = {
        {"Au", &data::metal_au}, {"Ag", &data::metal_ag}, {"Cu", &data::metal_cu}, {"Al", &data::metal_al}};
    for (const auto& metal : metals) {
      const data::ComplexIndexTable* t = metal.second;
      m[fmt::format("metal-{}-eta", metal.first)] = [t] { return from_table(t->eta); };
      m[fmt::format("metal-{}-k", metal.first)] = [t] { return from_table(t->k); };
    }
    return m;
  }();
  return r;
}

// Spectra are built on first use and kept; building one is cheap but not free (1 nm tables).
const Spectrum* cached(const std::string& name, const std::function<Spectrum()>& make) {
  static std::mutex mutex;
  static std::map<std::string, Spectrum, std::less<>> cache;
  std::lock_guard lock(mutex);
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, make()).first;
  return &it->second;
}

std::optional<float> parse_float(std::string_view s) {
  float v = 0.0f;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

std::optional<Spectrum> find_named_spectrum(std::string_view name) {
  constexpr std::string_view kBlackbody = "blackbody:";
  if (name.starts_with(kBlackbody)) {
    const auto kelvin = parse_float(name.substr(kBlackbody.size()));
    if (!kelvin) throw InputError(fmt::format("{}: expected blackbody:T with T a temperature in kelvin", name));
    return Spectrum::blackbody(*kelvin);
  }
  const auto it = registry().find(name);
  if (it == registry().end()) return std::nullopt;
  return *cached(it->first, it->second);
}

Spectrum named_spectrum(std::string_view name) {
  if (auto s = find_named_spectrum(name)) return *s;
  throw InputError(fmt::format("unknown spectrum \"{}\"; expected blackbody:T or one of: {}", name,
                               fmt::join(named_spectrum_names(), ", ")));
}

const std::vector<std::string>& named_spectrum_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [name, make] : registry()) v.push_back(name);
    return v;
  }();
  return names;
}

Spectrum spectrum_from_argument(std::string_view argument) {
  if (auto s = find_named_spectrum(argument)) return *s;
  const std::filesystem::path path{std::string(argument)};
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return read_spectrum_file(path);
  throw InputError(fmt::format("\"{}\" is neither a file nor a known spectrum; expected a file path, "
                               "blackbody:T or one of: {}",
                               argument, fmt::join(named_spectrum_names(), ", ")));
}

}  // namespace prism
