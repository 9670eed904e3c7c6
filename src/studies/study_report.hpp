#pragma once
// What a study's table says, read back from its folder (results.csv, study.json):
// the study's charts (report/svg_chart.hpp: one chart per metric against the first
// key, one curve per combination of the others), the countertorque study's
// recommendation, and the self-contained HTML page of `antservo report`.
#include <optional>
#include <string>
#include <vector>

#include "report/svg_chart.hpp"

namespace antservo::studies {

struct StudyTable {
  std::string dir, study_json, kind;
  std::vector<std::string> header, keys;
  std::vector<std::vector<std::string>> rows;  ///< results.csv's rows, then search.csv's (a countertorque study's bisection)
  std::size_t grid_rows = 0;                   ///< how many of the rows are the study's cases
  int column(const std::string& name) const;  ///< -1 when absent
  /// The cell as a number; NaN when empty, absent or not a number.
  double number(std::size_t row, const std::string& name) const;
};

/// Reads DIR/results.csv and DIR/study.json (std::runtime_error naming the file).
StudyTable read_study_table(const std::string& dir);

/// The countertorque study's answer (kind: countertorque): per combination of the
/// keys other than machine.countertorque_pressure, the smallest P_ct on the grid from
/// which every mesh stays closed (no backlash opening there or at any higher P_ct),
/// beside the hand value T_peak / (4 V_ct N); the recommended setting is the
/// largest of those smallest values (every mesh closed at every level studied).
struct CountertorqueGroup {
  std::string label;
  std::optional<double> smallest_closed_psi, hand_psi, heat_kW, rf_rms_mdeg;
  /// [lo, hi]: lo the largest P_ct run below smallest_closed_psi at which a mesh
  /// opened (none: closed from the lowest P_ct run), hi = smallest_closed_psi.
  std::optional<double> bracket_lo_psi;
  /// The other reading: where the smallest mesh-load margin (meshes.min_load_margin_Nm)
  /// against P_ct crosses zero, linear between the runs on either side.
  std::optional<double> margin_zero_psi;
  std::optional<double> ratio_to_hand;  ///< smallest_closed_psi / hand_psi
};
struct CountertorqueAnswer {
  std::string rule;
  std::optional<double> recommended_psi;
  std::vector<CountertorqueGroup> groups;
};
CountertorqueAnswer countertorque_answer(const StudyTable& t);

/// The study's charts (by its kind).
std::vector<report::Chart> study_charts(const StudyTable& t);

/// Writes DIR/study.svg (the charts) and, for kind countertorque, DIR/countertorque.json.
void write_study_outputs(const std::string& dir);

/// Writes DIR/report.html: one self-contained page (inline SVG, the tables, the study
/// file, the tool version and the files' hashes; no external resource). Returns its path.
std::string write_study_report(const std::string& dir);

}  // namespace antservo::studies
