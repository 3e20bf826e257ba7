// CIE illuminant HP1 (standard high-pressure sodium lamp).
//
// Source: CIE 015:2018 Colorimetry, 4th ed. (doi:10.25039/TR.015.2018),
// Table 11.x, illuminant HP1 (same values as CIE 015:2004 Tables Data).
// Relative spectral power distribution, 380-780 nm at 5 nm (81 values).
// Transcribed from colour-science/colour,
// colour/colorimetry/datasets/illuminants/sds.py (DATA_ILLUMINANTS_CIE['HP1']),
// and cross-checked value-by-value against privet-kitty/dufy,
// extra-data/illuminants-gas-discharge-lamps.lisp (+illum-hp1-arr+).

#include "spectrum/data/lamp_tables.h"

namespace prism::data {

namespace {

constexpr float kHp1[] = {
    1.90f, 2.20f, 2.50f, 2.70f, 3.10f, 4.30f, 3.80f, 4.20f,  // 380-415 nm
    4.80f, 5.19f, 5.89f, 7.39f, 7.89f, 5.69f, 12.89f, 6.69f,  // 420-455 nm
    4.30f, 20.78f, 12.99f, 6.69f, 1.40f, 1.50f, 3.20f, 18.18f,  // 460-495 nm
    56.24f, 2.90f, 2.10f, 13.39f, 2.10f, 2.00f, 2.20f, 2.30f,  // 500-535 nm
    2.60f, 5.10f, 11.39f, 15.48f, 20.78f, 55.64f, 254.03f, 56.14f,  // 540-575 nm
    111.78f, 297.98f, 142.55f, 334.84f, 189.40f, 117.78f, 79.92f, 108.09f,  // 580-615 nm
    46.85f, 38.16f, 32.47f, 28.37f, 25.37f, 22.98f, 20.38f, 19.78f,  // 620-655 nm
    17.78f, 16.78f, 19.18f, 17.98f, 13.69f, 9.99f, 8.19f, 7.59f,  // 660-695 nm
    6.99f, 6.79f, 6.49f, 6.39f, 6.09f, 5.99f, 5.79f, 5.79f,  // 700-735 nm
    5.79f, 5.79f, 6.39f, 5.99f, 5.59f, 31.97f, 27.87f, 5.89f,  // 740-775 nm
    6.69f,  // 780 nm
};

static_assert(sizeof(kHp1) / sizeof(kHp1[0]) == 81, "HP1 must have 81 samples (380-780 nm, 5 nm)");

}  // namespace

const RegularTable cie_hp1{380.0f, 5.0f, kHp1};

}  // namespace prism::data
