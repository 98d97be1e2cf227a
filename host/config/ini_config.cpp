// OpenRatSLAM INI reader and the built-in presets. One table (kKeys) names every key the engine
// understands, its section and the SystemConfig field it fills; parsing, duplicate detection and
// type checking all go through that table, so adding a parameter means adding one row.
#include "config/ini_config.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include "common/parameter_check.hpp"
#include "common/text_fields.hpp"

namespace ratslam {
namespace {

// A typed pointer into a SystemConfig; the variant alternative is the key's value type, so the
// table cannot pair a key with a parser of the wrong type.
using FieldRef = std::variant<int*, double*, bool*, std::string*>;

struct KeyEntry {
  const char* section;
  const char* key;
  FieldRef (*field)(SystemConfig&);
};

// Every key's name equals its struct field's name (OpenRatSLAM spelling).
#define RATSLAM_INI_KEY(section, group, name)                                 \
  KeyEntry {                                                                  \
    section, #name, [](SystemConfig& c) -> FieldRef { return &c.group.name; } \
  }

const KeyEntry kKeys[] = {
    {"general", "topic_root", [](SystemConfig& c) -> FieldRef { return &c.topic_root; }},

    RATSLAM_INI_KEY("ratslam", view, image_crop_x_min),
    RATSLAM_INI_KEY("ratslam", view, image_crop_x_max),
    RATSLAM_INI_KEY("ratslam", view, image_crop_y_min),
    RATSLAM_INI_KEY("ratslam", view, image_crop_y_max),
    RATSLAM_INI_KEY("ratslam", view, template_x_size),
    RATSLAM_INI_KEY("ratslam", view, template_y_size),
    RATSLAM_INI_KEY("ratslam", view, vt_match_threshold),
    RATSLAM_INI_KEY("ratslam", view, vt_shift_match),
    RATSLAM_INI_KEY("ratslam", view, vt_step_match),
    RATSLAM_INI_KEY("ratslam", view, vt_normalisation),
    RATSLAM_INI_KEY("ratslam", view, vt_patch_normalise),
    RATSLAM_INI_KEY("ratslam", view, vt_min_patch_normalisation_std),
    RATSLAM_INI_KEY("ratslam", view, vt_panoramic),

    RATSLAM_INI_KEY("ratslam", pose_cells, pc_dim_xy),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_dim_th),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_w_e_dim),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_w_e_var),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_w_i_dim),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_w_i_var),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_global_inhib),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_cell_x_size),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_vt_inject_energy),
    RATSLAM_INI_KEY("ratslam", pose_cells, pc_vt_restore),
    RATSLAM_INI_KEY("ratslam", pose_cells, vt_active_decay),
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_delta_pc_threshold),
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_anchor),  // ours: slam/pose_cell_params.hpp
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_anchor_energy),
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_anchor_uniqueness),
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_anchor_window),
    RATSLAM_INI_KEY("ratslam", pose_cells, exp_localise),

    RATSLAM_INI_KEY("ratslam", experience_map, exp_correction),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_loops),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_initial_em_deg),
    // Ours (OpenRatSLAM has relaxation only): slam/experience_map_params.hpp.
    RATSLAM_INI_KEY("ratslam", experience_map, exp_bounded_loops),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_loop_gate_m),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_loop_gate_fraction),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_loop_gate_rad),
    RATSLAM_INI_KEY("ratslam", experience_map, exp_loop_gate_rad_per_m),
    RATSLAM_INI_KEY("ratslam", experience_map, map_solver),
    RATSLAM_INI_KEY("ratslam", experience_map, map_robust),
    RATSLAM_INI_KEY("ratslam", experience_map, map_robust_scale),
    RATSLAM_INI_KEY("ratslam", experience_map, map_link_sigma_m),
    RATSLAM_INI_KEY("ratslam", experience_map, map_link_sigma_rad),
    RATSLAM_INI_KEY("ratslam", experience_map, map_loop_sigma_m),
    RATSLAM_INI_KEY("ratslam", experience_map, map_loop_sigma_rad),
    RATSLAM_INI_KEY("ratslam", experience_map, map_solver_iterations),
    RATSLAM_INI_KEY("ratslam", experience_map, map_local_size),
    RATSLAM_INI_KEY("ratslam", experience_map, map_final_solve),

    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_image_x_min),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_image_x_max),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_image_y_min),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_image_y_max),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vrot_image_x_min),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vrot_image_x_max),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vrot_image_y_min),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vrot_image_y_max),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, camera_fov_deg),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, camera_hz),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_scaling),
    RATSLAM_INI_KEY("visual_odometry", visual_odometry, vtrans_max),
    // max_shift_px is hard-coded in OpenRatSLAM (slen = 40), so it has no INI key.

    // [hsi] is ours (OpenRatSLAM has no HSI front end): frontends/hsi_params.hpp.
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, r_low),
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, r_high),
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, c),
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, d0),
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, stretch),
    RATSLAM_INI_KEY("hsi", hsi.homomorphic, stretch_sigmas),
    RATSLAM_INI_KEY("hsi", hsi, use_homomorphic),
    RATSLAM_INI_KEY("hsi", hsi, use_guided),
    RATSLAM_INI_KEY("hsi", hsi, guided_radius),
    RATSLAM_INI_KEY("hsi", hsi, guided_eps),

    // [sequence] is ours too: sequence_matching/sequence_params.hpp.
    RATSLAM_INI_KEY("sequence", sequence, length),
    RATSLAM_INI_KEY("sequence", sequence, speed_min),
    RATSLAM_INI_KEY("sequence", sequence, speed_max),
    RATSLAM_INI_KEY("sequence", sequence, speed_step),
    RATSLAM_INI_KEY("sequence", sequence, enhancement_radius),
    RATSLAM_INI_KEY("sequence", sequence, uniqueness_radius),
    RATSLAM_INI_KEY("sequence", sequence, uniqueness_threshold),
    RATSLAM_INI_KEY("sequence", sequence, map_uniqueness_threshold),
    RATSLAM_INI_KEY("sequence", sequence, map_uniqueness_threshold_other_traversal),
    RATSLAM_INI_KEY("sequence", sequence, exclude_recent),
    RATSLAM_INI_KEY("sequence", sequence, single_frame_loops),
    RATSLAM_INI_KEY("sequence", sequence, start_length),
    RATSLAM_INI_KEY("sequence", sequence, search),
    RATSLAM_INI_KEY("sequence", sequence, index_candidates),
    RATSLAM_INI_KEY("sequence", sequence, index_window),
    RATSLAM_INI_KEY("sequence", sequence, index_frames),
    RATSLAM_INI_KEY("sequence", sequence, index_cell),
    RATSLAM_INI_KEY("sequence", sequence, index_zscore_frames),
    RATSLAM_INI_KEY("sequence", sequence, index_localise_scan),
    RATSLAM_INI_KEY("sequence", sequence, fusion_weights),
};

#undef RATSLAM_INI_KEY

const char* const kSections[] = {"general", "ratslam",  "visual_odometry",
                                 "hsi",     "sequence", "draw"};

// [draw] holds OpenRatSLAM's viewer settings (its main_lv, main_pc and main_em read these and no
// others): accepted and ignored, as we draw nothing live from the config. Any other key there is
// a typo, reported like everywhere else.
const char* const kIgnoredDrawKeys[] = {"enable",         "vt_window_width", "vt_window_height",
                                        "posecells_size", "exp_map_size",    "media_path",
                                        "image_file"};

bool is_ignored_draw_key(const std::string& key) {
  return std::find(std::begin(kIgnoredDrawKeys), std::end(kIgnoredDrawKeys), key) !=
         std::end(kIgnoredDrawKeys);
}

std::string ignored_draw_keys() {
  std::string list;
  for (const char* key : kIgnoredDrawKeys) list += (list.empty() ? "" : ", ") + std::string(key);
  return list;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

class LineContext {
 public:
  LineContext(const std::string& source, int line) : source_(source), line_(line) {}
  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (line_ > 0) os << ":" << line_;  // 0: not from a file (a --set override)
    os << ": " << what;
    throw ConfigError(os.str());
  }
  [[noreturn]] void bad_value(const std::string& key, const std::string& value,
                              const std::string& expected) const {
    fail("key '" + key + "': value '" + value + "' is not " + expected);
  }

 private:
  const std::string& source_;
  int line_;
};

// from_chars parses the whole token or we reject it: "1.5" for an int key, "3x" or "" fail.
// A leading '+' is accepted because OpenRatSLAM's stream-based parsing accepts it.
template <typename T>
bool parse_number(const std::string& text, T& out) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return false;  // "+-5"
  }
  if (first == last) return false;
  T value{};
  const auto result = std::from_chars(first, last, value);
  if (result.ec != std::errc() || result.ptr != last) return false;
  out = value;
  return true;
}

void assign(const FieldRef& field, const std::string& key, const std::string& value,
            const LineContext& ctx) {
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, int>) {
          if (!parse_number(value, *target)) ctx.bad_value(key, value, "an integer");
        } else if constexpr (std::is_same_v<T, double>) {
          double v = 0.0;
          if (!parse_number(value, v) || !std::isfinite(v)) {
            ctx.bad_value(key, value, "a finite number");
          }
          *target = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          // OpenRatSLAM files write flags as 0/1; true/false are accepted as well.
          const std::string v = lower(value);
          if (v == "1" || v == "true") {
            *target = true;
          } else if (v == "0" || v == "false") {
            *target = false;
          } else {
            ctx.bad_value(key, value, "a boolean (0, 1, true, false)");
          }
        } else {
          *target = value;
        }
      },
      field);
}

const KeyEntry* find_key(const std::string& section, const std::string& key) {
  for (const auto& entry : kKeys) {
    if (section == entry.section && key == entry.key) return &entry;
  }
  return nullptr;
}

}  // namespace

SystemConfig parse_ini_config(const std::string& text, const std::string& source_name,
                              SystemConfig base) {
  SystemConfig config = std::move(base);
  std::string section;  // empty until the first [section] header
  std::set<std::string> seen_sections;
  std::set<std::string> seen_keys;  // "section/key"

  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const LineContext ctx(source_name, line_no);
    const std::string line = trim_whitespace(raw);  // also drops the CR of CRLF files
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;

    if (line[0] == '[') {
      if (line.back() != ']') ctx.fail("malformed section header '" + line + "'");
      section = trim_whitespace(line.substr(1, line.size() - 2));
      if (std::find(std::begin(kSections), std::end(kSections), section) == std::end(kSections)) {
        ctx.fail("unknown section [" + section +
                 "] (expected [general], [ratslam], [visual_odometry], [hsi], [sequence] or "
                 "[draw])");
      }
      if (!seen_sections.insert(section).second) ctx.fail("duplicate section [" + section + "]");
      continue;
    }

    const auto eq = line.find('=');
    if (eq == std::string::npos) ctx.fail("expected 'key = value', got '" + line + "'");
    const std::string key = trim_whitespace(line.substr(0, eq));
    const std::string value = trim_whitespace(line.substr(eq + 1));
    if (key.empty()) ctx.fail("missing key before '=' in '" + line + "'");
    if (section.empty()) ctx.fail("key '" + key + "' appears before any [section]");
    if (!seen_keys.insert(section + "/" + key).second) {
      ctx.fail("duplicate key '" + key + "' in section [" + section + "]");
    }
    if (section == "draw") {
      if (!is_ignored_draw_key(key))
        ctx.fail("unknown key '" + key +
                 "' in section [draw] (its known keys, all ignored: " + ignored_draw_keys() + ")");
      continue;
    }

    const KeyEntry* entry = find_key(section, key);
    if (entry == nullptr) ctx.fail("unknown key '" + key + "' in section [" + section + "]");
    assign(entry->field(config), key, value, ctx);
  }

  try {
    config.validate();
  } catch (const ParameterError& e) {
    throw ConfigError(source_name + ": " + e.what());
  }
  return config;
}

SystemConfig apply_config_overrides(SystemConfig config,
                                    const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const std::string source = "--set " + assignment;
    const LineContext ctx(source, 0);
    const auto dot = assignment.find('.');
    const auto eq = assignment.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq)
      ctx.fail("expected SECTION.KEY=VALUE, e.g. ratslam.vt_match_threshold=0.1");
    const std::string section = trim_whitespace(assignment.substr(0, dot));
    const std::string key = trim_whitespace(assignment.substr(dot + 1, eq - dot - 1));
    const std::string value = trim_whitespace(assignment.substr(eq + 1));
    const KeyEntry* entry = find_key(section, key);
    if (entry == nullptr) {
      std::string keys;
      for (const auto& e : kKeys)
        if (section == e.section) keys += (keys.empty() ? "" : ", ") + std::string(e.key);
      if (keys.empty())
        ctx.fail("unknown section '" + section +
                 "' (expected general, ratslam, visual_odometry, hsi or sequence)");
      ctx.fail("unknown key '" + key + "' in section [" + section + "] (its keys: " + keys + ")");
    }
    assign(entry->field(config), key, value, ctx);
  }
  // Validated once all are applied, so that a pair of keys may be changed together.
  try {
    config.validate();
  } catch (const ParameterError& e) {
    std::string given;
    for (const std::string& a : assignments) given += (given.empty() ? "" : " ") + a;
    throw ConfigError("--set " + given + ": " + e.what());
  }
  return config;
}

SystemConfig load_ini_config(const std::string& path, SystemConfig base) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ConfigError("cannot read config file '" + path + "'");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw ConfigError("error while reading config file '" + path + "'");
  return parse_ini_config(contents.str(), path, std::move(base));
}

namespace {

// The presets are INI text in OpenRatSLAM's own format, so each reads exactly like the config
// file it reproduces and goes through the same parser and validation as a user's file.
// Pose-cell wrap extent = pc_dim_xy * pc_cell_x_size: the network is a torus, so places farther
// apart than this alias onto the same cells (the experience map tells them apart).
struct Preset {
  const char* name;
  const char* ini;
  const char* base = nullptr;  //!< a preset whose keys `ini` starts from (null: the defaults)
};

const Preset kPresets[] = {
    // config_stlucia.txt.in: 640x480, 10 Hz, visual odometry. Wrap extent 30 * 2 m = 60 m.
    {"stlucia",
     "[general]\ntopic_root=stlucia\n"
     "[ratslam]\nimage_crop_x_min=40\nimage_crop_x_max=600\nimage_crop_y_min=150\n"
     "image_crop_y_max=300\nvt_match_threshold=0.085\ntemplate_x_size=60\ntemplate_y_size=10\n"
     "vt_shift_match=5\nvt_step_match=1\nvt_normalisation=0.4\npc_vt_restore=0.04\n"
     "pc_cell_x_size=2\npc_dim_xy=30\nexp_delta_pc_threshold=1.0\npc_vt_inject_energy=0.15\n"
     "vt_active_decay=1.0\nexp_loops=20\n"
     "[visual_odometry]\nvtrans_image_x_min=195\nvtrans_image_x_max=475\n"
     "vtrans_image_y_min=270\nvtrans_image_y_max=430\nvrot_image_x_min=195\n"
     "vrot_image_x_max=475\nvrot_image_y_min=75\nvrot_image_y_max=240\ncamera_fov_deg=53\n"
     "camera_hz=10\nvtrans_scaling=1000\nvtrans_max=20\n"},
    // config_irataus.txt.in: 416x240, wheel odometry. Wrap extent 11 * 0.015 m = 0.165 m.
    {"irat",
     "[general]\ntopic_root=irat_red\n"
     "[ratslam]\nimage_crop_y_max=150\ntemplate_x_size=60\ntemplate_y_size=20\n"
     "vt_shift_match=4\nvt_step_match=1\nvt_match_threshold=0.03\nvt_active_decay=1.0\n"
     "pc_dim_xy=11\npc_vt_inject_energy=0.1\npc_cell_x_size=0.015\n"
     "exp_delta_pc_threshold=2\nexp_loops=20\nexp_initial_em_deg=140\n"},
    // config_oxford_newcollege.txt.in: panoramic, odometry from the bag. Wrap extent 30 m.
    {"oxford",
     "[general]\ntopic_root=/newcollege/\n"
     "[ratslam]\nvt_match_threshold=0.054\ntemplate_x_size=60\ntemplate_y_size=10\n"
     "vt_panoramic=1\nvt_patch_normalise=2\npc_cell_x_size=1.0\npc_dim_xy=30\n"
     "exp_delta_pc_threshold=2.0\npc_vt_inject_energy=0.2\nvt_active_decay=1.0\n"
     "exp_loops=100\n"},
    // The built-in synthetic route of `ratslam demo`: 320x120 images at 10 Hz, a 96 m loop
    // driven twice at about 4 m/s, odometry from its CSV. Wrap extent 30 m, smaller than the
    // loop, as on St Lucia: loop closure comes from view injection, not from the torus.
    {"demo",
     "[general]\ntopic_root=demo\n"
     "[ratslam]\ntemplate_x_size=60\ntemplate_y_size=10\nvt_match_threshold=0.045\n"
     "vt_shift_match=5\nvt_step_match=1\nvt_normalisation=0.4\npc_dim_xy=30\n"
     "pc_cell_x_size=1.0\npc_vt_inject_energy=0.15\npc_vt_restore=0.04\n"
     "vt_active_decay=1.0\nexp_delta_pc_threshold=1.0\nexp_loops=20\n"
     "[visual_odometry]\ncamera_hz=10\n"},
    // Gardens Point Walking (hand-held, 960x540 day / 640x360 night, no odometry: visual
    // odometry). Template size, patch normalisation and threshold tuned on day_left ->
    // day_right only (docs/results.md); no crop, so traversals of different sizes work.
    {"gardens_point",
     "[general]\ntopic_root=gardens_point\n"
     "[ratslam]\ntemplate_x_size=32\ntemplate_y_size=16\nvt_match_threshold=0.105\n"
     "vt_shift_match=5\nvt_step_match=1\nvt_patch_normalise=2\n"
     "vt_min_patch_normalisation_std=0.002\npc_dim_xy=30\npc_cell_x_size=1\n"
     "pc_vt_restore=0.04\nexp_delta_pc_threshold=1.0\nexp_loops=20\n"
     "[visual_odometry]\ncamera_fov_deg=60\n"},
    // The default when no --config/--preset is given: gardens_point (any image size: no crop,
    // odometry over the whole image) with the map settings issue 21 chose on its tuning pair
    // (a sequence match re-seats the packet on the experience made at the matched frame; finer
    // experiences) and sequences that may close a loop 20 frames back, so a single sequence
    // revisiting itself soon (RTAB-Map's samples: 40 frames) is searchable, and that reach the
    // map only as unique as a jump must be (exp_anchor_uniqueness), unless they match a frame of
    // an earlier traversal, a traversal's first frames searched with a sequence from its fifth
    // frame on, and a +-20-frame enhancement window (both chosen on day_left -> day_right, and
    // both what `tune --pick worst-set` picks on all five development rows with each row's own
    // front end and L), and that tuning's uniqueness threshold, 0.15, for the runs that decide at
    // one threshold (run, localise; eval and match sweep it); docs/results.md, "The default
    // preset", "A threshold for the map", "Matches of an earlier traversal", "A traversal's first
    // frames", "The sequence settings again", "general's start_length and radius by ratslam
    // tune").
    {"general",
     "[general]\ntopic_root=general\n"
     "[ratslam]\nexp_delta_pc_threshold=0.5\nexp_anchor=reseat\nexp_anchor_uniqueness=0.25\n"
     "exp_localise=mapping\n"
     "[sequence]\nexclude_recent=20\nmap_uniqueness_threshold=0.25\n"
     "map_uniqueness_threshold_other_traversal=0\nstart_length=5\nenhancement_radius=20\n"
     "uniqueness_threshold=0.15\n",
     "gardens_point"},
    // The TUC SLAM runs (map-only: wheel odometry at 10 Hz, external loop candidates; about
    // 0.4 m/s indoors). Wrap extent 30 * 0.5 m = 15 m, shorter than the corridor: the
    // experience map tells the aliased places apart. Chosen on Lecture Hall (docs/results.md).
    {"tuc",
     "[general]\ntopic_root=tuc\n"
     "[ratslam]\ntemplate_x_size=60\ntemplate_y_size=10\npc_dim_xy=30\npc_cell_x_size=0.5\n"
     "exp_delta_pc_threshold=1.0\n"
     "pc_vt_inject_energy=0.15\nvt_active_decay=1.0\nexp_loops=20\n"},
};

}  // namespace

std::vector<ConfigEntry> config_entries(const SystemConfig& config) {
  SystemConfig copy = config;  // the table hands out mutable pointers; read them from a copy
  std::vector<ConfigEntry> entries;
  for (const auto& entry : kKeys) {
    std::string value = std::visit(
        [](auto* field) -> std::string {
          using T = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<T, std::string>) {
            return *field;
          } else if constexpr (std::is_same_v<T, bool>) {
            return *field ? "1" : "0";
          } else {
            char buffer[64];
            const auto result = std::to_chars(buffer, buffer + sizeof buffer, *field);
            return std::string(buffer, result.ptr);
          }
        },
        entry.field(copy));
    entries.push_back({entry.section, entry.key, std::move(value)});
  }
  return entries;
}

std::string format_ini_config(const SystemConfig& config) {
  std::string text, section;
  for (const ConfigEntry& e : config_entries(config)) {
    if (e.section != section) {
      section = e.section;
      text += "[" + section + "]\n";
    }
    text += e.key + "=" + e.value + "\n";
  }
  return text;
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

SystemConfig preset_config(const std::string& name) {
  for (const Preset& p : kPresets)
    if (name == p.name)
      return parse_ini_config(p.ini, "preset '" + name + "'",
                              p.base ? preset_config(p.base) : SystemConfig{});
  std::string valid;
  for (const auto& n : preset_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw ConfigError("unknown preset '" + name + "' (valid presets: " + valid + ")");
}

}  // namespace ratslam
