#include "registry/frontend_registry.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

using Names = std::vector<std::string>;

TEST(FrontEndRegistry, NamesAreUniqueAndEveryRunFrontEndHasAHelpLineAndAStoreKind) {
  std::set<std::string> seen;
  for (const FrontEndEntry& e : front_end_registry()) {
    EXPECT_TRUE(seen.insert(e.name).second) << e.name;
    EXPECT_FALSE(e.help.empty()) << e.name;
    if (e.make_view_cells) {
      EXPECT_FALSE(e.view_cell_kind.empty()) << e.name;
    }
  }
  EXPECT_EQ(find_front_end("bogus"), nullptr);
}

// The lists the commands offered before the registry, in the same order.
TEST(FrontEndRegistry, OffersTheFrontEndsEachCommandOffered) {
  EXPECT_EQ(front_end_names([](const FrontEndEntry& e) { return bool(e.make_view_cells); }),
            (Names{"raw", "hsi", "ft", "gist", "semantic"}));
  EXPECT_EQ(eval::eval_frontend_names(),
            (Names{"raw", "hsi", "ft", "gist", "semantic", "semantic_nolabels"}));
  EXPECT_EQ(sequence_matching::sequence_frontend_names(), (Names{"raw", "hsi", "ft", "gist"}));
}

// What the map store writes as view_cell_kind for each front end.
TEST(FrontEndRegistry, MapStoreViewCellKinds) {
  EXPECT_EQ(find_front_end("raw")->view_cell_kind, "templates");
  EXPECT_EQ(find_front_end("hsi")->view_cell_kind, "templates");
  EXPECT_EQ(find_front_end("ft")->view_cell_kind, "templates");
  EXPECT_EQ(find_front_end("gist")->view_cell_kind, "gsom");
  EXPECT_EQ(find_front_end("semantic")->view_cell_kind, "semantic");
}

TEST(FrontEndRegistry, OnlyRawWithoutSequencesLeavesTheViewCellsToTheSystem) {
  SystemConfig config;
  for (const FrontEndEntry& e : front_end_registry())
    if (e.make_view_cells) {
      EXPECT_EQ(needs_own_view_cells(e, config), e.name != "raw") << e.name;
    }
  config.sequence.length = 5;
  EXPECT_TRUE(needs_own_view_cells(*find_front_end("raw"), config));
}

TEST(FrontEndRegistry, JoinsNamesAsTheMessagesDo) {
  EXPECT_EQ(join_front_end_names({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join_front_end_names({"a", "b", "c"}, " or "), "a, b or c");
  EXPECT_EQ(join_front_end_names({"a"}, " or "), "a");
  EXPECT_EQ(join_front_end_names({}), "");
}

TEST(FrontEndRegistry, UnknownNamesAreRefusedNamingTheValidOnes) {
  EXPECT_ERROR_MENTIONING(std::invalid_argument, eval::make_eval_frontend("bogus", SystemConfig{}),
                          "valid: raw, hsi, ft, gist, semantic, semantic_nolabels");
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          sequence_matching::make_frame_descriptor_encoder("semantic", {}),
                          "has no sequence descriptor (valid: raw, hsi, ft, gist)");
  // The semantic view cells need their detector options: not from a configuration alone.
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          make_view_cells("semantic", SystemConfig{},
                                          engine::create_backend(engine::BackendKind::kCpu)),
                          "unknown front end 'semantic' (valid: raw, hsi, ft, gist)");
}

TEST(FrontEndRegistry, ViewCellsOfEachConfigOnlyFrontEndStartEmptyAndSequencesWrapThem) {
  SystemConfig config = preset_config("demo");
  for (const std::string name : {"raw", "hsi", "ft", "gist"}) {
    auto cells = make_view_cells(name, config, engine::create_backend(engine::BackendKind::kCpu));
    ASSERT_NE(cells, nullptr) << name;
    EXPECT_EQ(cells->size(), 0u) << name;
  }
  config.sequence.length = 3;
  for (const std::string name : {"raw", "gist"}) {
    auto cells = make_view_cells(name, config, engine::create_backend(engine::BackendKind::kCpu));
    EXPECT_NE(dynamic_cast<sequence_matching::SequenceViewCells*>(cells.get()), nullptr) << name;
  }
}

TEST(FrontEndRegistry, HelpListsEachRunFrontEndWithItsLine) {
  const std::string help = front_end_option_help();
  EXPECT_EQ(help.rfind("image front end: raw: OpenRatSLAM's SAD templates; hsi: ", 0), 0u) << help;
  EXPECT_NE(help.find("; semantic: semantic-pixel templates"), std::string::npos) << help;
  EXPECT_EQ(help.find("semantic_nolabels"), std::string::npos) << help;  // eval only
}

}  // namespace
}  // namespace ratslam
