#pragma once
#include <span>
namespace prism::data {
// Measured values at irregular wavelengths (nm, ascending).
struct IrregularTable { std::span<const float> lambda_nm; std::span<const float> values; };
// Complex refractive index eta + i k of a metal, both tabulated on the same wavelengths.
struct ComplexIndexTable { const char* metal; IrregularTable eta, k; const char* source; };
extern const ComplexIndexTable metal_au, metal_ag, metal_cu, metal_al;
// Sellmeier form n² = 1 + Σ B_i λ²/(λ² − C_i), λ in µm, C_i in µm².
// Stored as double so the published digits survive unchanged.
struct SellmeierCoefficients { const char* name; double B[3]; double C[3]; const char* source; };
extern const SellmeierCoefficients glass_bk7, glass_baf10, glass_fk51a, glass_lasf9, glass_sf5, glass_sf10, glass_sf11, glass_fused_silica;
}
