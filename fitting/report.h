// The fit report a person looks at (paper Figures 5, 6 and 7): the eigen textures in a
// diverging colour map with their variance explained, the coefficients against force with
// the spline curves, the variance explained per component, and the examples beside their
// reconstructions with M components.
#pragma once
#include <string>

#include "fitting/fit.h"

namespace blanch::fitting {

/// Writes into `dir`: eigen_U<k>.png (with a colour bar in units of U), eigen.png (sheet),
/// coefficients.png and variance.png (each with an .svg twin), reconstructions.png,
/// summary.txt.
void write_fit_report(const PreparedSet& prepared, const FitResult& fit, const std::string& dir);

/// An eigen texture (channel k of the model's eigen image) as a display image: the
/// diverging map of U / max|U| (0 white), mid grey outside the analysis mask.
Image eigen_texture_picture(const FingertipModel& model, const Image& analysis_mask, int k);

/// max |U_k| over the eigen image: the value at the ends of eigen_U<k>.png's colour bar.
float eigen_peak(const FingertipModel& model, int k);

}  // namespace blanch::fitting
