#pragma once
// The transports every material and BSDF is compiled for: the photon tracer's wavelength counts
// (1, 4, 8, 16, 32; the camera's is 4) and RGB. Material files instantiate their templates with
// PRISM_FOR_EACH_TRANSPORT(MACRO), MACRO(W) being applied to each.
#include "spectrum/sampled_spectrum.h"

#define PRISM_FOR_EACH_TRANSPORT(MACRO)  \
  MACRO(::prism::SampledWavelengths<1>)  \
  MACRO(::prism::SampledWavelengths<4>)  \
  MACRO(::prism::SampledWavelengths<8>)  \
  MACRO(::prism::SampledWavelengths<16>) \
  MACRO(::prism::SampledWavelengths<32>) \
  MACRO(::prism::RgbChannels)
