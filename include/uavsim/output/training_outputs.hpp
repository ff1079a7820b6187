#pragma once
// The files of `uavsim train --output=DIR` (docs/scaling.md): training.csv, the learning curve, a row at
// each of the trainer's reports; validation.csv, the final model against the references on the validation
// layouts; summary.json, what was trained and how. Text only: src/cli/train_command.cpp writes them.

#include <string>
#include <vector>

#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/train/ddqn_trainer.hpp"

namespace uavsim {

/// training.csv's header line.
std::string ddqn_curve_header();
/// A line of training.csv: its fields empty where the row has no value (NaN: no update yet, so no loss; no
/// episode of the network's own, so no mean return), as a CSV reader takes a missing value.
std::string ddqn_curve_line(const DdqnTrainingRow& row);

/// A validation layout's returns: the reference's, greedy's and the model's (discounted).
struct DdqnValidationRow {
  int nodes = 0;                  ///< n of the layout
  double reference_return = 0.0;  ///< ils's
  double greedy_return = 0.0;     ///< nearest-neighbour's
  double ddqn_return = 0.0;       ///< the model's, greedy decoding
};
/// validation.csv: a line per layout (numbered from 1), with greedy's and the model's gaps to the reference.
std::string ddqn_validation_csv(const std::vector<DdqnValidationRow>& rows);

/// summary.json: the model file, its size, whether the training was interrupted or stopped early, the
/// model's settings and training records.
std::string ddqn_training_summary(const std::string& model_file, const DdqnModel& model, bool interrupted,
                                  bool stopped_early);

}  // namespace uavsim
