#include "io/experience_map_io.hpp"

#include <iomanip>
#include <limits>

#include "io/atomic_file.hpp"

namespace ratslam {

nlohmann::json experience_map_to_json(const ExperienceMap& map) {
  nlohmann::json experiences = nlohmann::json::array();
  for (const Experience& e : map.experiences())
    experiences.push_back({{"id", e.id},
                           {"x", e.x},
                           {"y", e.y},
                           {"th", e.th},
                           {"template_id", e.view_id},
                           {"time", e.time}});
  nlohmann::json links = nlohmann::json::array();
  for (const ExperienceLink& l : map.links())
    links.push_back({{"from", l.from},
                     {"to", l.to},
                     {"d", l.d},
                     {"heading", l.heading_rad},
                     {"facing", l.facing_rad},
                     {"dt", l.dt}});
  nlohmann::json objects = nlohmann::json::array();
  for (const MapObject& o : map.objects()) {
    const MapObjectPlacement at = map.place(o);
    objects.push_back({{"experience_id", o.experience_id},
                       {"label", o.label},
                       {"score", o.score},
                       {"frame", o.frame},
                       {"bearing", o.bearing_rad},
                       {"has_range", o.has_range},
                       {"range", o.range_m},
                       {"extent", o.extent_m},
                       {"x", at.x},
                       {"y", at.y},
                       {"th", at.th}});
  }
  return {{"experiences", experiences}, {"links", links}, {"objects", objects}};
}

void write_experience_map_json(const ExperienceMap& map, const std::string& path) {
  write_file_atomically(path, experience_map_to_json(map).dump(1) + "\n");
}

void write_experience_map_csv(const ExperienceMap& map, const std::string& experiences_path,
                              const std::string& links_path) {
  constexpr int kDigits = std::numeric_limits<double>::max_digits10;
  AtomicFile nodes(experiences_path);
  nodes.stream() << std::setprecision(kDigits) << "id,x,y,th,template_id,time\n";
  for (const Experience& e : map.experiences())
    nodes.stream() << e.id << ',' << e.x << ',' << e.y << ',' << e.th << ',' << e.view_id << ','
                   << e.time << '\n';
  AtomicFile edges(links_path);
  edges.stream() << std::setprecision(kDigits) << "from,to,d,heading,facing,dt\n";
  for (const ExperienceLink& l : map.links())
    edges.stream() << l.from << ',' << l.to << ',' << l.d << ',' << l.heading_rad << ','
                   << l.facing_rad << ',' << l.dt << '\n';
  nodes.commit();
  edges.commit();
}

}  // namespace ratslam
