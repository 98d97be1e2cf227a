// Exporting the experience map: JSON (experiences and links in one document) and CSV (one file
// for nodes, one for links). Both are written atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "slam/experience_map.hpp"

namespace ratslam {

//! {"experiences": [{"id","x","y","th","template_id","time"}...],
//!  "links": [{"from","to","d","heading","facing","dt"}...],
//!  "objects": [{"experience_id","label","score","frame","bearing","has_range","range","extent",
//!               "x","y","th"}...]}; metres, radians, seconds. An object's x, y, th is its
//!  placement in the map frame (ExperienceMap::place): the centroid when has_range, else the
//!  experience's position and the map-frame direction of the line of sight.
nlohmann::json experience_map_to_json(const ExperienceMap& map);
void write_experience_map_json(const ExperienceMap& map, const std::string& path);
//! experiences.csv: id,x,y,th,template_id,time; links.csv: from,to,d,heading,facing,dt.
void write_experience_map_csv(const ExperienceMap& map, const std::string& experiences_path,
                              const std::string& links_path);

}  // namespace ratslam
