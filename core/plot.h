// Line and scatter plots rendered to an image with a built-in bitmap font (core/text.h), for
// the reports a person would rather look at than read: coefficients against force (paper
// Figure 7), validation error, forces against time. No external plotting dependency.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/vec.h"

namespace blanch {

struct PlotSeries {
    enum class Style { Line, Points, LinePoints };
    std::string label;               // shown in the legend; empty: not listed
    std::vector<double> x, y;        // same length
    Rgb color{0.12f, 0.47f, 0.71f};  // display (sRGB-encoded) colour in [0, 1]
    Style style = Style::Line;
};

struct PlotSpec {
    std::string title, x_label, y_label;
    std::vector<PlotSeries> series;
    std::vector<double> x_markers;       // vertical dashed lines (e.g. rendered frames)
    std::optional<double> y_min, y_max;  // default: from the data, padded
    std::optional<double> x_min, x_max;
    int width = 800, height = 500;
};

/// Draws axes with "nice" ticks and numeric labels, series, legend, title. The image holds
/// display-referred sRGB values in [0, 1], 3 channels (write with write_png(..., false)).
Image render_plot(const PlotSpec& spec);

/// render_plot + atomic PNG write.
void write_plot_png(const std::string& path, const PlotSpec& spec);

/// Several plots stacked vertically in one image (e.g. one panel per PCA component).
Image stack_vertically(const std::vector<Image>& panels);

}  // namespace blanch
