// Tests of the OpenRatSLAM INI reader: the three shipped config files must load unchanged and
// give the documented values, the presets must equal them, and bad input must name the key.
#include "config/ini_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/expect_error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

const std::string kConfigDir = std::string(RATSLAM_SHARED_DATA_DIR) + "/openratslam_configs";

#define SKIP_WITHOUT_CONFIGS() RATSLAM_SHARED_DATA_OR_SKIP(kConfigDir)

// Every field of SystemConfig, so a preset that drifts from its file fails here.
void expect_same(const SystemConfig& a, const SystemConfig& b) {
  EXPECT_EQ(a.topic_root, b.topic_root);
  const auto& v = a.view;
  const auto& w = b.view;
  EXPECT_EQ(v.image_crop_x_min, w.image_crop_x_min);
  EXPECT_EQ(v.image_crop_x_max, w.image_crop_x_max);
  EXPECT_EQ(v.image_crop_y_min, w.image_crop_y_min);
  EXPECT_EQ(v.image_crop_y_max, w.image_crop_y_max);
  EXPECT_EQ(v.template_x_size, w.template_x_size);
  EXPECT_EQ(v.template_y_size, w.template_y_size);
  EXPECT_EQ(v.vt_match_threshold, w.vt_match_threshold);
  EXPECT_EQ(v.vt_shift_match, w.vt_shift_match);
  EXPECT_EQ(v.vt_step_match, w.vt_step_match);
  EXPECT_EQ(v.vt_normalisation, w.vt_normalisation);
  EXPECT_EQ(v.vt_patch_normalise, w.vt_patch_normalise);
  EXPECT_EQ(v.vt_min_patch_normalisation_std, w.vt_min_patch_normalisation_std);
  EXPECT_EQ(v.vt_panoramic, w.vt_panoramic);
  const auto& p = a.pose_cells;
  const auto& q = b.pose_cells;
  EXPECT_EQ(p.pc_dim_xy, q.pc_dim_xy);
  EXPECT_EQ(p.pc_dim_th, q.pc_dim_th);
  EXPECT_EQ(p.pc_w_e_dim, q.pc_w_e_dim);
  EXPECT_EQ(p.pc_w_e_var, q.pc_w_e_var);
  EXPECT_EQ(p.pc_w_i_dim, q.pc_w_i_dim);
  EXPECT_EQ(p.pc_w_i_var, q.pc_w_i_var);
  EXPECT_EQ(p.pc_global_inhib, q.pc_global_inhib);
  EXPECT_EQ(p.pc_cell_x_size, q.pc_cell_x_size);
  EXPECT_EQ(p.pc_vt_inject_energy, q.pc_vt_inject_energy);
  EXPECT_EQ(p.pc_vt_restore, q.pc_vt_restore);
  EXPECT_EQ(p.vt_active_decay, q.vt_active_decay);
  EXPECT_EQ(p.exp_delta_pc_threshold, q.exp_delta_pc_threshold);
  EXPECT_EQ(a.experience_map.exp_correction, b.experience_map.exp_correction);
  EXPECT_EQ(a.experience_map.exp_loops, b.experience_map.exp_loops);
  EXPECT_EQ(a.experience_map.exp_initial_em_deg, b.experience_map.exp_initial_em_deg);
  const auto& o = a.visual_odometry;
  const auto& r = b.visual_odometry;
  EXPECT_EQ(o.vtrans_image_x_min, r.vtrans_image_x_min);
  EXPECT_EQ(o.vtrans_image_x_max, r.vtrans_image_x_max);
  EXPECT_EQ(o.vtrans_image_y_min, r.vtrans_image_y_min);
  EXPECT_EQ(o.vtrans_image_y_max, r.vtrans_image_y_max);
  EXPECT_EQ(o.vrot_image_x_min, r.vrot_image_x_min);
  EXPECT_EQ(o.vrot_image_x_max, r.vrot_image_x_max);
  EXPECT_EQ(o.vrot_image_y_min, r.vrot_image_y_min);
  EXPECT_EQ(o.vrot_image_y_max, r.vrot_image_y_max);
  EXPECT_EQ(o.camera_fov_deg, r.camera_fov_deg);
  EXPECT_EQ(o.camera_hz, r.camera_hz);
  EXPECT_EQ(o.vtrans_scaling, r.vtrans_scaling);
  EXPECT_EQ(o.vtrans_max, r.vtrans_max);
  EXPECT_EQ(o.max_shift_px, r.max_shift_px);
}

// The code defaults are not a valid config on their own (template_x_size 1 cannot hold
// vt_shift_match 25), so text snippets are parsed on top of a base with a real template width.
SystemConfig valid_base() {
  SystemConfig c;
  c.view.template_x_size = 60;
  return c;
}

// Expects parse_ini_config to throw ConfigError whose message contains every given fragment.
void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  SCOPED_TRACE("parsing:\n" + text);
  test::expect_error_mentioning<ConfigError>(
      [&] { parse_ini_config(text, "test.ini", valid_base()); }, fragments);
}

TEST(IniConfig, StLuciaFileGivesDocumentedValues) {
  SKIP_WITHOUT_CONFIGS();
  const SystemConfig c = load_ini_config(kConfigDir + "/config_stlucia.txt.in");
  EXPECT_EQ(c.topic_root, "stlucia");
  EXPECT_EQ(c.view.image_crop_x_min, 40);
  EXPECT_EQ(c.view.image_crop_x_max, 600);
  EXPECT_EQ(c.view.image_crop_y_min, 150);
  EXPECT_EQ(c.view.image_crop_y_max, 300);
  EXPECT_EQ(c.view.template_x_size, 60);
  EXPECT_EQ(c.view.template_y_size, 10);
  EXPECT_DOUBLE_EQ(c.view.vt_match_threshold, 0.085);
  EXPECT_EQ(c.view.vt_shift_match, 5);
  EXPECT_EQ(c.view.vt_step_match, 1);
  EXPECT_DOUBLE_EQ(c.view.vt_normalisation, 0.4);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_vt_restore, 0.04);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_cell_x_size, 2.0);
  EXPECT_EQ(c.pose_cells.pc_dim_xy, 30);
  EXPECT_DOUBLE_EQ(c.pose_cells.exp_delta_pc_threshold, 1.0);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_vt_inject_energy, 0.15);
  EXPECT_DOUBLE_EQ(c.pose_cells.vt_active_decay, 1.0);
  EXPECT_EQ(c.experience_map.exp_loops, 20);
  EXPECT_EQ(c.visual_odometry.vtrans_image_x_min, 195);
  EXPECT_EQ(c.visual_odometry.vtrans_image_x_max, 475);
  EXPECT_EQ(c.visual_odometry.vtrans_image_y_min, 270);
  EXPECT_EQ(c.visual_odometry.vtrans_image_y_max, 430);
  EXPECT_EQ(c.visual_odometry.vrot_image_x_min, 195);
  EXPECT_EQ(c.visual_odometry.vrot_image_x_max, 475);
  EXPECT_EQ(c.visual_odometry.vrot_image_y_min, 75);
  EXPECT_EQ(c.visual_odometry.vrot_image_y_max, 240);
  EXPECT_DOUBLE_EQ(c.visual_odometry.camera_fov_deg, 53.0);
  EXPECT_DOUBLE_EQ(c.visual_odometry.camera_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.visual_odometry.vtrans_scaling, 1000.0);
  EXPECT_DOUBLE_EQ(c.visual_odometry.vtrans_max, 20.0);
  // Keys the file omits keep the code defaults.
  EXPECT_FALSE(c.view.vt_panoramic);
  EXPECT_EQ(c.view.vt_patch_normalise, 0);
  EXPECT_EQ(c.pose_cells.pc_dim_th, 36);
  EXPECT_EQ(c.pose_cells.pc_w_e_dim, 7);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_global_inhib, 0.00002);
  EXPECT_DOUBLE_EQ(c.experience_map.exp_correction, 0.5);
  EXPECT_DOUBLE_EQ(c.experience_map.exp_initial_em_deg, 90.0);
  // Wrap extent of the pose-cell torus, section 9: 60 m.
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_dim_xy * c.pose_cells.pc_cell_x_size, 60.0);
}

TEST(IniConfig, IratFileGivesDocumentedValues) {
  SKIP_WITHOUT_CONFIGS();
  const SystemConfig c = load_ini_config(kConfigDir + "/config_irataus.txt.in");
  EXPECT_EQ(c.topic_root, "irat_red");
  EXPECT_EQ(c.view.image_crop_y_max, 150);
  EXPECT_EQ(c.view.template_x_size, 60);
  EXPECT_EQ(c.view.template_y_size, 20);
  EXPECT_EQ(c.view.vt_shift_match, 4);
  EXPECT_EQ(c.view.vt_step_match, 1);
  EXPECT_DOUBLE_EQ(c.view.vt_match_threshold, 0.03);
  EXPECT_EQ(c.pose_cells.pc_dim_xy, 11);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_vt_inject_energy, 0.1);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_cell_x_size, 0.015);
  EXPECT_DOUBLE_EQ(c.pose_cells.exp_delta_pc_threshold, 2.0);
  EXPECT_EQ(c.experience_map.exp_loops, 20);
  EXPECT_DOUBLE_EQ(c.experience_map.exp_initial_em_deg, 140.0);
  // Defaults for what the file omits.
  EXPECT_EQ(c.view.image_crop_x_min, 0);
  EXPECT_EQ(c.view.image_crop_x_max, -1);
  EXPECT_EQ(c.view.image_crop_y_min, 0);
  EXPECT_DOUBLE_EQ(c.view.vt_normalisation, 0.0);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_vt_restore, 0.05);
  EXPECT_DOUBLE_EQ(c.visual_odometry.camera_fov_deg, 50.0);
  EXPECT_EQ(c.visual_odometry.vtrans_image_x_max, -1);
  EXPECT_NEAR(c.pose_cells.pc_dim_xy * c.pose_cells.pc_cell_x_size, 0.165, 1e-12);
}

TEST(IniConfig, OxfordFileGivesDocumentedValues) {
  SKIP_WITHOUT_CONFIGS();
  const SystemConfig c = load_ini_config(kConfigDir + "/config_oxford_newcollege.txt.in");
  EXPECT_EQ(c.topic_root, "/newcollege/");
  EXPECT_DOUBLE_EQ(c.view.vt_match_threshold, 0.054);
  EXPECT_EQ(c.view.template_x_size, 60);
  EXPECT_EQ(c.view.template_y_size, 10);
  EXPECT_TRUE(c.view.vt_panoramic);
  EXPECT_EQ(c.view.vt_patch_normalise, 2);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_cell_x_size, 1.0);
  EXPECT_EQ(c.pose_cells.pc_dim_xy, 30);
  EXPECT_DOUBLE_EQ(c.pose_cells.exp_delta_pc_threshold, 2.0);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_vt_inject_energy, 0.2);
  EXPECT_EQ(c.experience_map.exp_loops, 100);
  // Defaults for what the file omits.
  EXPECT_EQ(c.view.vt_shift_match, 25);
  EXPECT_EQ(c.view.vt_step_match, 5);
  EXPECT_EQ(c.view.image_crop_y_max, -1);
  EXPECT_DOUBLE_EQ(c.experience_map.exp_initial_em_deg, 90.0);
  EXPECT_DOUBLE_EQ(c.pose_cells.pc_dim_xy * c.pose_cells.pc_cell_x_size, 30.0);
}

TEST(IniConfig, PresetsEqualTheShippedFiles) {
  SKIP_WITHOUT_CONFIGS();
  const std::pair<const char*, const char*> pairs[] = {
      {"stlucia", "config_stlucia.txt.in"},
      {"irat", "config_irataus.txt.in"},
      {"oxford", "config_oxford_newcollege.txt.in"},
  };
  for (const auto& [preset, file] : pairs) {
    SCOPED_TRACE(preset);
    expect_same(preset_config(preset), load_ini_config(kConfigDir + "/" + file));
  }
}

TEST(IniConfig, DemoPresetIsValidAndMatchesTheRoute) {
  const SystemConfig c = preset_config("demo");
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.view.template_x_size, 60);
  EXPECT_EQ(c.view.template_y_size, 10);
  EXPECT_EQ(c.view.image_crop_x_max, -1);  // no crop
  EXPECT_EQ(c.pose_cells.pc_dim_xy, 30);
  EXPECT_DOUBLE_EQ(c.visual_odometry.camera_hz, 10.0);
}

TEST(IniConfig, PresetNamesAndUnknownPreset) {
  const auto names = preset_names();
  ASSERT_EQ(names, (std::vector<std::string>{"stlucia", "irat", "oxford", "demo", "gardens_point",
                                             "general", "tuc"}));
  for (const auto& n : names) EXPECT_NO_THROW(preset_config(n)) << n;
  // The message lists the valid names.
  EXPECT_ERROR_MENTIONING(ConfigError, preset_config("nowhere"), {"nowhere", "stlucia"});
}

// The default preset takes any image size: no crop, odometry over the whole image; a sequence
// match re-seats the packet (issue 21's map settings).
TEST(IniConfig, GeneralPresetHasNoPixelRegions) {
  const SystemConfig c = preset_config("general");
  EXPECT_EQ(c.view.image_crop_x_max, -1);
  EXPECT_EQ(c.view.image_crop_y_max, -1);
  EXPECT_EQ(c.visual_odometry.vtrans_image_x_max, -1);
  EXPECT_EQ(c.visual_odometry.vrot_image_y_max, -1);
  EXPECT_EQ(c.view.template_x_size, 32);
  EXPECT_EQ(c.pose_cells.anchor_kind(), ExperienceAnchorKind::kReseat);
  EXPECT_EQ(c.sequence.exclude_recent, 20);
  EXPECT_EQ(c.sequence.map_uniqueness_threshold, 0.25);  // as exp_anchor_uniqueness
  EXPECT_EQ(c.sequence.map_uniqueness_threshold_other_traversal, 0.0);
  EXPECT_EQ(c.sequence.map_threshold(true), 0.0);
  EXPECT_EQ(c.sequence.map_threshold(false), 0.25);
  EXPECT_EQ(c.sequence.start_length, 5);  // a traversal's first frames: a sequence from the 5th
  EXPECT_EQ(c.sequence.enhancement_radius, 20);
  EXPECT_EQ(c.sequence.uniqueness_threshold, 0.15);  // tune's pick on the development rows
  EXPECT_EQ(c.pose_cells.exp_localise, "mapping");   // localise places as mapping would
  EXPECT_EQ(SystemConfig{}.sequence.uniqueness_threshold, 0.5);
  EXPECT_EQ(SystemConfig{}.sequence.start_length, 0);  // elsewhere, as before
}

TEST(IniConfig, CrlfWhitespaceAndCommentsAccepted) {
  const std::string text =
      "; comment\r\n[general]\r\ntopic_root = abc \r\n   \t\r\n"
      "# another\r\n[ratslam]\r\ntemplate_x_size=12\r\n  vt_match_threshold\t=\t0.07\r\n"
      "vt_panoramic = true\r\n[draw]\r\nmedia_path=@MEDIA_PATH@\r\n";
  const SystemConfig c = parse_ini_config(text, "crlf.ini", valid_base());
  EXPECT_EQ(c.topic_root, "abc");
  EXPECT_EQ(c.view.template_x_size, 12);
  EXPECT_DOUBLE_EQ(c.view.vt_match_threshold, 0.07);
  EXPECT_TRUE(c.view.vt_panoramic);
}

TEST(IniConfig, MissingKeysKeepBaseValues) {
  SystemConfig base = preset_config("stlucia");
  const SystemConfig c = parse_ini_config("[ratslam]\nexp_loops = 7\n", "override.ini", base);
  EXPECT_EQ(c.experience_map.exp_loops, 7);
  EXPECT_EQ(c.view.image_crop_x_min, 40);
  EXPECT_EQ(c.topic_root, "stlucia");
  const SystemConfig empty = parse_ini_config("", "empty.ini", valid_base());
  expect_same(empty, valid_base());
}

TEST(IniConfig, UnknownKeyNamesFileLineAndKey) {
  expect_error("[ratslam]\ntemplate_x_size=60\nvt_match_treshold=0.1\n",
               {"test.ini", ":3", "vt_match_treshold"});
  // A real key in the wrong section is unknown there.
  expect_error("[general]\nexp_loops=3\n", {"test.ini:2", "exp_loops", "general"});
}

// [draw]: OpenRatSLAM's viewer keys are ignored; anything else there is a typo.
TEST(IniConfig, DrawKeysOpenRatSlamReadsAreIgnoredOthersAreErrors) {
  const SystemConfig c = parse_ini_config(
      "[draw]\nenable=1\nvt_window_width=416\nvt_window_height=480\nposecells_size=250\n"
      "exp_map_size=500\nmedia_path=/tmp\nimage_file=x.png\n",
      "draw.ini", valid_base());
  expect_same(c, valid_base());
  expect_error("[draw]\nenable=1\nvt_window_widht=416\n",
               {"test.ini:3", "vt_window_widht", "[draw]", "vt_window_width", "image_file"});
}

TEST(IniConfig, UnknownSectionNamesFileAndLine) {
  expect_error("[ratslam]\nexp_loops=3\n[viewer]\n", {"test.ini:3", "viewer"});
  expect_error("exp_loops=3\n", {"test.ini:1", "exp_loops"});  // key before any section
  expect_error("[ratslam\n", {"test.ini:1"});
}

TEST(IniConfig, BadValuesNameKeyValueAndLine) {
  expect_error("[ratslam]\nvt_step_match=1.5\n", {"test.ini:2", "vt_step_match", "1.5"});
  expect_error("[ratslam]\nvt_match_threshold=abc\n", {"test.ini:2", "vt_match_threshold", "abc"});
  expect_error("[ratslam]\nvt_match_threshold=0.1x\n", {"vt_match_threshold", "0.1x"});
  expect_error("[ratslam]\nvt_match_threshold=nan\n", {"vt_match_threshold", "nan"});
  expect_error("[ratslam]\nexp_loops=\n", {"test.ini:2", "exp_loops"});
  expect_error("[ratslam]\nvt_panoramic=2\n", {"vt_panoramic", "2"});
  expect_error("[ratslam]\npc_dim_xy 30\n", {"test.ini:2", "pc_dim_xy"});
  expect_error("[ratslam]\npc_dim_xy=99999999999999\n", {"pc_dim_xy"});  // int overflow
}

TEST(IniConfig, DuplicatesAreErrors) {
  expect_error("[ratslam]\nexp_loops=3\nexp_loops = 4\n", {"test.ini:3", "exp_loops"});
  expect_error("[ratslam]\nexp_loops=3\n[ratslam]\n", {"test.ini:3", "ratslam"});
  expect_error("[draw]\nenable=1\nenable=0\n", {"test.ini:3", "enable"});
}

TEST(IniConfig, OutOfRangeValueNamesKeyAndSource) {
  expect_error("[ratslam]\nvt_step_match = 0\n", {"test.ini", "vt_step_match"});
  expect_error("[ratslam]\npc_dim_xy = 0\n", {"test.ini", "pc_dim_xy"});
  // A rule across keys: the shifted template must still overlap itself.
  expect_error("[ratslam]\ntemplate_x_size = 8\nvt_shift_match = 5\n", {"vt_shift_match"});
}

TEST(IniConfig, HsiSectionSetsTheHsiFrontEnd) {
  const SystemConfig c = parse_ini_config(
      "[hsi]\nd0 = 20\nr_low=0.25\nr_high=1.5\nc=2\nstretch=0\nstretch_sigmas=3\n"
      "use_guided=0\nuse_homomorphic=1\nguided_radius=4\nguided_eps=0.01\n",
      "test.ini", valid_base());
  EXPECT_DOUBLE_EQ(c.hsi.homomorphic.d0, 20.0);
  EXPECT_DOUBLE_EQ(c.hsi.homomorphic.r_low, 0.25);
  EXPECT_DOUBLE_EQ(c.hsi.homomorphic.r_high, 1.5);
  EXPECT_DOUBLE_EQ(c.hsi.homomorphic.c, 2.0);
  EXPECT_FALSE(c.hsi.homomorphic.stretch);
  EXPECT_DOUBLE_EQ(c.hsi.homomorphic.stretch_sigmas, 3.0);
  EXPECT_FALSE(c.hsi.use_guided);
  EXPECT_TRUE(c.hsi.use_homomorphic);
  EXPECT_EQ(c.hsi.guided_radius, 4);
  EXPECT_DOUBLE_EQ(c.hsi.guided_eps, 0.01);
  // Without [hsi] the paper's defaults hold.
  const SystemConfig d = parse_ini_config("[ratslam]\nexp_loops=3\n", "test.ini", valid_base());
  EXPECT_DOUBLE_EQ(d.hsi.homomorphic.d0, 10.0);
  EXPECT_EQ(d.hsi.guided_radius, 2);
  expect_error("[hsi]\nd0 = 0\n", {"test.ini", "d0"});
  expect_error("[hsi]\nguided_radius = 0\n", {"test.ini", "guided_radius"});
  expect_error("[hsi]\nguided_eps = -1\n", {"test.ini", "guided_eps"});
  expect_error("[hsi]\nvt_match_threshold = 0.1\n", {"test.ini:2", "vt_match_threshold"});
}

TEST(IniConfig, LoadMissingFileIsConfigError) {
  EXPECT_ERROR_MENTIONING(ConfigError, load_ini_config("/nonexistent/dir/cfg.ini"),
                          "/nonexistent/dir/cfg.ini");
}

TEST(IniConfig, LoadReportsPathInErrors) {
  const test::TempDir dir("ratslam_ini_config_test");
  const std::string path = dir.str("bad.ini");
  {
    std::ofstream out(path, std::ios::binary);
    out << "[ratslam]\r\n\r\nbogus_key = 1\r\n";
  }
  EXPECT_ERROR_MENTIONING(ConfigError, load_ini_config(path), {path + ":3", "bogus_key"});
}

}  // namespace
TEST(IniConfig, SetOverridesChangeOneKeyWithTheFilesValidation) {
  const SystemConfig base = preset_config("stlucia");
  const SystemConfig c = apply_config_overrides(
      base, {"ratslam.vt_match_threshold=0.1", "visual_odometry.camera_hz = 20"});
  EXPECT_DOUBLE_EQ(c.view.vt_match_threshold, 0.1);
  EXPECT_DOUBLE_EQ(c.visual_odometry.camera_hz, 20.0);
  EXPECT_EQ(c.view.template_x_size, base.view.template_x_size);  // the rest kept
  // The same config as a file with the key changed.
  const SystemConfig file = parse_ini_config(
      "[ratslam]\nvt_match_threshold=0.1\n"
      "[visual_odometry]\ncamera_hz=20\n",
      "f", base);
  EXPECT_EQ(format_ini_config(c), format_ini_config(file));
  // Applied together, then validated: a pair that is only valid jointly is accepted.
  const SystemConfig pair =
      apply_config_overrides(base, {"ratslam.template_x_size=8", "ratslam.vt_shift_match=2"});
  EXPECT_EQ(pair.view.template_x_size, 8);
}

TEST(IniConfig, SetOverrideErrorsNameTheAssignment) {
  const SystemConfig base = preset_config("demo");
  auto expect_set_error = [&](const std::string& assignment,
                              std::initializer_list<std::string> parts) {
    test::expect_error_mentioning<ConfigError>([&] { apply_config_overrides(base, {assignment}); },
                                               parts);
  };
  expect_set_error("ratslam.vt_match_threshold=abc",
                   {"--set ratslam.vt_match_threshold=abc", "vt_match_threshold", "abc"});
  expect_set_error("ratslam.vt_match_treshold=0.1",
                   {"unknown key 'vt_match_treshold'", "vt_match_threshold"});  // lists the keys
  expect_set_error("viewer.x=1", {"unknown section 'viewer'"});
  expect_set_error("vt_match_threshold=0.1", {"SECTION.KEY=VALUE"});
  expect_set_error("ratslam.vt_match_threshold", {"SECTION.KEY=VALUE"});
  expect_set_error("ratslam.vt_step_match=0", {"--set ratslam.vt_step_match=0", "vt_step_match"});
  // No line number: the override is not from a file.
  try {
    apply_config_overrides(base, {"ratslam.exp_loops=x"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set ratslam.exp_loops=x: ", 0), 0u) << e.what();
  }
}

}  // namespace ratslam
