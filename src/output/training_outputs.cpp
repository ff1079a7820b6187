#include "uavsim/output/training_outputs.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "uavsim/common/text.hpp"

namespace uavsim {

namespace {

std::string csv_number(double v) { return std::isnan(v) ? "nan" : shortest_text(v); }
std::string curve_field(double v) { return std::isnan(v) ? std::string() : shortest_text(v); }

}  // namespace

std::string ddqn_curve_header() {
  return "step,episodes,updates,epsilon,learning_rate,loss,margin_loss,mean_return,validation_gap,wall_s\n";
}

std::string ddqn_curve_line(const DdqnTrainingRow& r) {
  return std::to_string(r.step) + "," + std::to_string(r.episodes) + "," + std::to_string(r.updates) + "," +
         curve_field(r.epsilon) + "," + curve_field(r.learning_rate) + "," + curve_field(r.loss) + "," +
         curve_field(r.margin_loss) + "," + curve_field(r.mean_return) + "," + curve_field(r.validation_gap) + "," +
         curve_field(r.wall_s) + "\n";
}

std::string ddqn_validation_csv(const std::vector<DdqnValidationRow>& rows) {
  std::string csv = "layout,nodes,reference_return,greedy_return,ddqn_return,greedy_gap,ddqn_gap\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DdqnValidationRow& r = rows[i];
    const double reference = r.reference_return;
    csv += std::to_string(i + 1) + "," + std::to_string(r.nodes) + "," + csv_number(reference) + "," +
           csv_number(r.greedy_return) + "," + csv_number(r.ddqn_return) + "," +
           csv_number((reference - r.greedy_return) / std::abs(reference)) + "," +
           csv_number((reference - r.ddqn_return) / std::abs(reference)) + "\n";
  }
  return csv;
}

std::string ddqn_training_summary(const std::string& model_file, const DdqnModel& model, bool interrupted,
                                  bool stopped_early) {
  const nlohmann::json summary = {{"model", model_file},
                                  {"parameters", model.parameters.size()},
                                  {"interrupted", interrupted},
                                  {"stopped_early", stopped_early},
                                  {"settings", model.settings},
                                  {"training", model.training}};
  return summary.dump(2) + "\n";
}

}  // namespace uavsim
