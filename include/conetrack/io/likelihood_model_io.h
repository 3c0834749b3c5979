// Learned likelihood models (likelihood/histogram_model.h) as HDF5 files.
//
// Layout (h5py-readable; strings UTF-8, numbers float64):
//   /                     attributes format = "conetrack.likelihood",
//                         version = 1, manifest = JSON text (training inputs),
//                         histograms = the groups below, e.g. ["edge/scale_1"]
//   /<cue>/<key>/         one group per histogram; <key> = "scale_<sigma>"
//                         with the scale printed %g (e.g. scale_2, scale_0.5);
//                         attributes cue, scale, num_on, num_off (sample counts)
//     bin_edges  [B+1]    increasing
//     count_on   [B]      raw counts
//     count_off  [B]
//     p_on       [B]      smoothed densities per unit response
//     p_off      [B]
//     log_ratio  [B]      log p_on - log p_off
// Errors (missing file, wrong format attribute, missing dataset, sizes that
// disagree, non-increasing edges, non-finite values) are InputError naming the
// file and the object.
#pragma once

#include <filesystem>

#include "conetrack/likelihood/histogram_model.h"

namespace conetrack::io {

void WriteLikelihoodModel(const std::filesystem::path& path,
                          const likelihood::LikelihoodModel& model);
likelihood::LikelihoodModel ReadLikelihoodModel(const std::filesystem::path& path);

}  // namespace conetrack::io
