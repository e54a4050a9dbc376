// Manual personalization of influence regions (Garchery, Egges and Magnenat-Thalmann 2005 §2.3):
// a designer's edits, kept in their own human-edited YAML file on top of the automatic result.
// buildInfluence() applies them after every build, so they survive a rebuild of the table.
//
//   # keep the upper lip out of the lower lip's region, and widen the chin's
//   regions:
//     - fdp: "2.3"
//       axis: y            # x, y, z or all
//       exclude: [812, 813, 840]
//     - fdp: "2.1"
//       reach: 1.3         # > 1 grows the region, < 1 shrinks it
//       weights:           # set (paint) weights; 0 removes the vertex
//         - {vertex: 77, weight: 0.5}
//
// Strict reading through config/schema.h: unknown keys, wrong types and out-of-range numbers are
// rejected with file:line:column; ids and vertex indices are checked against the model at build time.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config/schema.h"

namespace mien::face::offline {

struct WeightOverride {
  std::uint32_t vertex = 0;
  double weight = 0;  // 0..1, the share of the FDP's motion; 0 removes the vertex

  void describe(config::Schema& s) {
    s.field("vertex", vertex, "Vertex index in the sub-mesh.", {.required = true});
    s.field("weight", weight, "Weight to set, 0..1 (0 removes the vertex).", {.min = 0.0, .max = 1.0, .required = true});
  }
};

struct RegionOverride {
  static constexpr std::array<std::string_view, 4> kAxes = {"x", "y", "z", "all"};

  std::string fdp;           // MPEG-4 id, e.g. "2.3"
  std::string axis = "all";  // which displacement pass the edit applies to
  std::uint32_t mesh = 0;    // sub-mesh index the FDP's region lives on
  double reach = 1.0;        // scales the FDP's balanced distance and reach (region size)
  std::vector<std::uint32_t> exclude;    // vertices removed from the region
  std::vector<WeightOverride> weights;   // weights set after the automatic build

  void describe(config::Schema& s) {
    s.field("fdp", fdp, "Feature point id, e.g. \"2.3\".", {.required = true});
    s.field("axis", axis, "Displacement pass: x, y, z or all.", {.choices = kAxes});
    s.field("mesh", mesh, "Sub-mesh index of the region.");
    s.field("reach", reach, "Scale of the region's reach (1 = automatic).", {.min = 0.05, .max = 20.0});
    s.field("exclude", exclude, "Vertices to keep out of the region.");
    s.field("weights", weights, "Weights to set (paint), applied after the automatic build.");
  }
};

struct InfluenceOverrides {
  std::vector<RegionOverride> regions;
  std::string source = "overrides";  // names the file in messages; not a key

  void describe(config::Schema& s) {
    s.field("regions", regions, "Edits of single regions, applied in order after every build.");
  }
};

// Reads an override file. Throws InputError naming the file, line and key.
InfluenceOverrides loadInfluenceOverrides(const std::filesystem::path& file);

}  // namespace mien::face::offline
