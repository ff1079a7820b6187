#include "study/gather.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "study/statistics.hpp"
#include "text.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/model/decision_problem.hpp"

namespace uavsim {

namespace fs = std::filesystem;
using study_text::csv_field;
using study_text::shortest_text;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The rounds mode's metrics, the keys of summary.json's mission_totals that an evaluation has not.
constexpr const char* kMissionMetrics[] = {"served",     "failures",    "battery_swaps",
                                           "collected_bytes", "lost_bytes", "nodes_alive",
                                           "mean_age_of_information_s"};
constexpr std::size_t kMissionMetricCount = std::size(kMissionMetrics);

/// Whether any row came from a rounds-mode run (only then has runs.csv the mission's columns).
bool any_mission(const std::vector<GatheredRow>& rows) {
  for (const GatheredRow& row : rows) {
    if (row.mission) return true;
  }
  return false;
}

double number_or_nan(const nlohmann::json& value) { return value.is_number() ? value.get<double>() : kNaN; }

/// The identifying columns of a run's combination.
std::string combination_columns(const SweepRun& run) {
  std::string out = csv_field(run.combination) + "," + csv_field(run.scenario) + "," + csv_field(run.case_name);
  for (const std::string& value : run.values) out.append(",").append(csv_field(value));
  return out;
}

std::string combination_header(const SweepSpec& spec) {
  std::string out = "combination,scenario,case";
  for (const SweepDimension& d : spec.vary) out.append(",").append(csv_field(d.key));
  return out;
}

/// Rows grouped by (combination, policy), in the order the groups first appear.
std::vector<std::vector<const GatheredRow*>> groups_of(const std::vector<GatheredRow>& rows) {
  std::vector<std::vector<const GatheredRow*>> groups;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (const GatheredRow& row : rows) {
    auto [it, fresh] = index.emplace(std::make_pair(row.run->combination, row.policy), groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(&row);
  }
  return groups;
}

SampleSummary summarize_metric(const std::vector<const GatheredRow*>& group, std::size_t metric) {
  std::vector<double> values;
  for (const GatheredRow* row : group) {
    if (!std::isnan(row->metrics[metric])) values.push_back(row->metrics[metric]);
  }
  return summarize(values);
}

}  // namespace

const std::vector<std::string>& gathered_metrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"revenue", "discounted_return", "energy_j", "distance_m", "duration_s", "mean_delay_s"};
    for (int p = 1; p <= kMaxPriority; ++p) n.push_back("mean_delay_s_p" + std::to_string(p));
    for (const char* m : kMissionMetrics) n.emplace_back(m);
    return n;
  }();
  return names;
}

std::vector<GatheredRow> gather_runs(const std::vector<SweepRun>& runs) {
  std::vector<GatheredRow> rows;
  for (const SweepRun& run : runs) {
    const fs::path file = run.dir / "summary.json";
    std::ifstream in(file);
    nlohmann::json summary;
    try {
      summary = nlohmann::json::parse(in);
      for (const nlohmann::json& policy_run : summary.at("runs")) {
        // The evaluation round, or in the rounds mode the mission's totals (the same keys).
        const bool mission = policy_run.contains("mission_totals");
        const nlohmann::json& e = mission ? policy_run.at("mission_totals") : policy_run.at("evaluation");
        GatheredRow row;
        row.run = &run;
        row.mission = mission;
        row.policy = policy_run.at("policy").get<std::string>();
        row.episodes = policy_run.at("episodes").get<long long>();
        for (const nlohmann::json& node : e.at("order")) {
          row.order += (row.order.empty() ? "" : " ") + std::to_string(node.get<int>());
        }
        double delay_sum_s = 0.0;
        int served = 0;
        for (const nlohmann::json& d : e.at("service_delay_s")) {
          if (d.is_number()) {
            delay_sum_s += d.get<double>();
            ++served;
          }
        }
        row.metrics = {number_or_nan(e.at("revenue")),    number_or_nan(e.at("discounted_return")),
                       number_or_nan(e.at("energy_j")),   number_or_nan(e.at("distance_m")),
                       number_or_nan(e.at("duration_s")), served > 0 ? delay_sum_s / served : kNaN};
        const nlohmann::json& by_priority = e.at("mean_delay_s_by_priority");
        for (int p = 1; p <= kMaxPriority; ++p) {
          const std::string key = std::to_string(p);
          row.metrics.push_back(by_priority.contains(key) ? number_or_nan(by_priority[key]) : kNaN);
        }
        for (const char* m : kMissionMetrics) row.metrics.push_back(mission ? number_or_nan(e.at(m)) : kNaN);
        rows.push_back(std::move(row));
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("cannot read " + file.string() + ": " + e.what());
    }
  }
  return rows;
}

std::string runs_csv(const SweepSpec& spec, const std::vector<GatheredRow>& rows) {
  // A sweep without rounds-mode runs has no mission columns, rather than columns of nan.
  const std::size_t columns = gathered_metrics().size() - (any_mission(rows) ? 0 : kMissionMetricCount);
  std::string out = combination_header(spec) + ",seed,policy,episodes";
  for (std::size_t m = 0; m < columns; ++m) out.append(",").append(gathered_metrics()[m]);
  out += ",order,run_dir\n";
  const fs::path root = fs::absolute(spec.output_dir).lexically_normal();
  for (const GatheredRow& row : rows) {
    out += combination_columns(*row.run) + "," + std::to_string(row.run->effective_seed) + "," + csv_field(row.policy) +
           "," + std::to_string(row.episodes);
    for (std::size_t m = 0; m < columns; ++m) out.append(",").append(shortest_text(row.metrics[m]));
    out.append(",").append(csv_field(row.order)).append(",");
    out.append(csv_field(row.run->dir.lexically_relative(root).string())).append("\n");
  }
  return out;
}

std::string summary_csv(const SweepSpec& spec, const std::vector<GatheredRow>& rows) {
  std::string out = combination_header(spec) + ",policy,metric,n,mean,stddev,ci95_half_width,ci95_low,ci95_high\n";
  for (const auto& group : groups_of(rows)) {
    const GatheredRow& first = *group.front();
    for (std::size_t m = 0; m < gathered_metrics().size(); ++m) {
      const SampleSummary s = summarize_metric(group, m);
      if (s.n == 0) continue;  // a priority class that the scenario does not have
      out += combination_columns(*first.run) + "," + csv_field(first.policy) + "," + gathered_metrics()[m] + "," +
             std::to_string(s.n) + "," + shortest_text(s.mean) + "," + shortest_text(s.stddev) + "," + shortest_text(s.ci_half_width) + "," +
             shortest_text(s.ci_low()) + "," + shortest_text(s.ci_high()) + "\n";
    }
  }
  return out;
}

std::string summary_table(const std::vector<GatheredRow>& rows) {
  std::size_t width = 11, policy_width = 10;
  for (const GatheredRow& row : rows) {
    width = std::max(width, row.run->combination.size());
    policy_width = std::max(policy_width, row.policy.size());
  }
  const int w = static_cast<int>(width), pw = static_cast<int>(policy_width);
  std::string out = format_text("%-*s  %-*s %3s  %24s  %20s\n", w, "combination", pw, "policy", "n", "revenue (95% CI)",
                                "energy_kJ (95% CI)");
  auto with_ci = [](const SampleSummary& s, double scale, int decimals) {
    if (std::isnan(s.ci_half_width)) return format_text("%.*f", decimals, s.mean * scale);
    return format_text("%.*f +- %.*f", decimals, s.mean * scale, decimals, s.ci_half_width * scale);
  };
  for (const auto& group : groups_of(rows)) {
    const SampleSummary revenue = summarize_metric(group, 0);
    const SampleSummary energy = summarize_metric(group, 2);
    out += format_text("%-*s  %-*s %3d  %24s  %20s\n", w, group.front()->run->combination.c_str(), pw,
                       group.front()->policy.c_str(), revenue.n, with_ci(revenue, 1.0, 1).c_str(),
                       with_ci(energy, 1e-3, 3).c_str());
  }
  return out;
}

void write_gathered(const SweepSpec& spec, const std::vector<GatheredRow>& rows) {
  const std::string runs = runs_csv(spec, rows);
  const std::string summary = summary_csv(spec, rows);
  write_files_atomically({{spec.output_dir / "runs.csv", runs}, {spec.output_dir / "summary.csv", summary}});
}

}  // namespace uavsim
