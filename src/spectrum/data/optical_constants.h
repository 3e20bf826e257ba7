#pragma once
#include <cmath>
#include <span>
namespace prism::data {
// Measured values at irregular wavelengths (nm, ascending).
struct IrregularTable { std::span<const float> lambda_nm; std::span<const float> values; };
// Complex refractive index eta + i k of a metal, both tabulated on the same wavelengths.
struct ComplexIndexTable { const char* metal; IrregularTable eta, k; const char* source; };
extern const ComplexIndexTable metal_au, metal_ag, metal_cu, metal_al, metal_cuzn;
// Index of a transparent crystal: n² = A + B / (λ² − C) + D λ² + E λ⁴, λ in µm, C in µm²,
// published for lambda_min_nm ≤ λ ≤ lambda_max_nm.
struct DispersionFormula {
  const char* name;
  double A, B, C, D, E;
  float lambda_min_nm, lambda_max_nm;
  const char* source;
  double n(double lambda_um) const {
    const double l2 = lambda_um * lambda_um;
    return std::sqrt(A + B / (l2 - C) + D * l2 + E * l2 * l2);
  }
};
extern const DispersionFormula dielectric_mgo, dielectric_tio2;
// Sellmeier form n² = 1 + Σ B_i λ²/(λ² − C_i), λ in µm, C_i in µm².
// Stored as double so the published digits survive unchanged.
struct SellmeierCoefficients { const char* name; double B[3]; double C[3]; const char* source; };
extern const SellmeierCoefficients glass_bk7, glass_baf10, glass_fk51a, glass_lasf9, glass_sf5, glass_sf10, glass_sf11, glass_fused_silica;
}
