#pragma once
// A balance::Region as a self-contained SVG document (tool code).
//   dimension 2: the CoM polygon filled in the x-y plane, the contact points projected on it,
//                axes with ticks in meters, a legend and a scale bar.
//   dimension 3: three orthographic views (top x-y, front x-z, side y-z) of the polytope: its
//                faces' edges over the filled silhouette, the contact points and their
//                normals, with the same scale in every view.
// A region without vertices (e.g. empty) is drawn as the contacts alone with a note.
#include <string>
#include <string_view>
#include <vector>

#include "balance/problem.hpp"
#include "balance/region.hpp"

namespace balance::io {

// contact_names may be shorter than problem.contacts (missing names are not drawn).
[[nodiscard]] std::string region_to_svg(const Region& region, const BalanceProblem& problem,
                                        const std::vector<std::string>& contact_names,
                                        std::string_view title);

}  // namespace balance::io
