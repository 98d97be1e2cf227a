#include "store/store_tables.hpp"

namespace ratslam::store {

const Table<MetaRow>& meta_table() {
  using R = MetaRow;
  static const Table<R> table("meta", {{"key", &R::key, kPrimaryKey}, {"value", &R::value}}, "",
                              "WITHOUT ROWID");
  return table;
}

const Table<ConfigRow>& config_table() {
  using R = ConfigRow;
  static const Table<R> table("config",
                              {{"section", &R::section}, {"key", &R::key}, {"value", &R::value}},
                              "PRIMARY KEY(section, key)", "WITHOUT ROWID");
  return table;
}

const Table<ViewCellRow>& view_cells_table() {
  using R = ViewCellRow;
  static const Table<R> table("view_cells", {{"id", &R::id, kPrimaryKey},
                                             {"data", &R::data},
                                             {"mean", &R::mean, kNullable},
                                             {"annotation", &R::annotation}});
  return table;
}

const Table<ExperienceRow>& experiences_table() {
  using R = ExperienceRow;
  static const Table<R> table("experiences", {{"id", &R::id, kPrimaryKey},
                                              {"x", &R::x},
                                              {"y", &R::y},
                                              {"th", &R::th},
                                              {"view_id", &R::view_id},
                                              {"time", &R::time},
                                              {"pc_x", &R::pc_x},
                                              {"pc_y", &R::pc_y},
                                              {"pc_th", &R::pc_th}});
  return table;
}

const Table<LinkRow>& links_table() {
  using R = LinkRow;
  static const Table<R> table("links", {{"id", &R::id, kPrimaryKey},
                                        {"from_id", &R::from_id},
                                        {"to_id", &R::to_id},
                                        {"d", &R::d},
                                        {"heading_rad", &R::heading_rad},
                                        {"facing_rad", &R::facing_rad},
                                        {"dt", &R::dt}});
  return table;
}

const Table<ObjectRow>& objects_table() {
  using R = ObjectRow;
  static const Table<R> table("objects", {{"id", &R::id, kPrimaryKey},
                                          {"experience_id", &R::experience_id},
                                          {"label", &R::label},
                                          {"score", &R::score},
                                          {"frame", &R::frame},
                                          {"bearing_rad", &R::bearing_rad},
                                          {"has_range", &R::has_range},
                                          {"range_m", &R::range_m},
                                          {"extent_m", &R::extent_m}});
  return table;
}

const Table<FrameRow>& frames_table() {
  using R = FrameRow;
  static const Table<R> table("frames", {{"frame", &R::frame, kPrimaryKey},
                                         {"name", &R::name},
                                         {"time", &R::time},
                                         {"view_id", &R::view_id},
                                         {"view_is_new", &R::view_is_new},
                                         {"view_error", &R::view_error, kNullable},
                                         {"view_relative_rad", &R::view_relative_rad},
                                         {"action", &R::action},
                                         {"action_src", &R::action_src},
                                         {"action_dest", &R::action_dest},
                                         {"action_relative_rad", &R::action_relative_rad},
                                         {"experience_id", &R::experience_id},
                                         {"pc_x", &R::pc_x},
                                         {"pc_y", &R::pc_y},
                                         {"pc_th", &R::pc_th},
                                         {"map_x", &R::map_x},
                                         {"map_y", &R::map_y},
                                         {"map_th", &R::map_th}});
  return table;
}

const Table<RunStateRow>& run_state_table() {
  using R = RunStateRow;
  static const Table<R> table("run_state", {{"id", &R::id, "PRIMARY KEY CHECK (id = 1)"},
                                            {"frames", &R::frames},
                                            {"time", &R::time},
                                            // pose cells
                                            {"pose_cells", &R::pose_cells},
                                            {"pose_cell_views", &R::pose_cell_views},
                                            {"current_view", &R::current_view},
                                            {"view_delta_th_cells", &R::view_delta_th_cells},
                                            {"best_x", &R::best_x},
                                            {"best_y", &R::best_y},
                                            {"best_th", &R::best_th},
                                            // experience selector
                                            {"selector_current", &R::selector_current},
                                            {"selector_previous_view", &R::selector_previous_view},
                                            // experience map
                                            {"map_current", &R::map_current},
                                            {"accum_dx", &R::accum_dx},
                                            {"accum_dy", &R::accum_dy},
                                            {"accum_dt", &R::accum_dt},
                                            {"facing", &R::facing},
                                            {"map_time", &R::map_time},
                                            // sequence position
                                            {"image_width", &R::image_width},
                                            {"image_height", &R::image_height},
                                            {"segment", &R::segment},
                                            // visual odometry
                                            {"visual_odometry", &R::visual_odometry},
                                            {"vo_width", &R::vo_width},
                                            {"vo_height", &R::vo_height},
                                            {"vo_previous_trans", &R::vo_previous_trans},
                                            {"vo_previous_rot", &R::vo_previous_rot},
                                            // the view cells' front-end record
                                            {"view_cells_front_end", &R::view_cells_front_end}});
  return table;
}

const Table<SessionRow>& sessions_table() {
  using R = SessionRow;
  static const Table<R> table("sessions", {{"session", &R::session, kPrimaryKey},
                                           {"first_frame", &R::first_frame},
                                           {"frames", &R::frames},
                                           {"input", &R::input},
                                           {"started", &R::started}});
  return table;
}

const Table<PoseCellViewRow>& pose_cell_views_table() {
  using R = PoseCellViewRow;
  static const Table<R> table("pose_cell_views", {{"id", &R::id, kPrimaryKey},
                                                  {"x", &R::x},
                                                  {"y", &R::y},
                                                  {"th", &R::th},
                                                  {"decay", &R::decay}});
  return table;
}

const Table<SequenceFrameRow>& sequence_frames_table() {
  using R = SequenceFrameRow;
  static const Table<R> table("sequence_frames", {{"frame", &R::frame, kPrimaryKey},
                                                  {"template_id", &R::template_id},
                                                  {"descriptor", &R::descriptor}});
  return table;
}

std::string map_store_schema() {
  std::string sql;
  for (const std::string& statement :
       {meta_table().create_sql(), config_table().create_sql(), view_cells_table().create_sql(),
        experiences_table().create_sql(), links_table().create_sql(), objects_table().create_sql(),
        frames_table().create_sql(), run_state_table().create_sql(), sessions_table().create_sql(),
        pose_cell_views_table().create_sql(), sequence_frames_table().create_sql()})
    sql += statement + ";\n";
  return sql;
}

}  // namespace ratslam::store
