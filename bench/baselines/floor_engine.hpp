#pragma once
// The bare SimGrid engine of the floor programs (simgrid_floor.cpp, fleet_floor.cpp): the network settings
// uavsim's simulation uses (CM02, no cross traffic, no TCP window), so that their activities cost what
// uavsim's cost.

#include <simgrid/s4u.hpp>

#include <memory>
#include <string>
#include <vector>

namespace uavsim::bench {

inline std::unique_ptr<simgrid::s4u::Engine> floor_engine(const std::string& program) {
  std::vector<std::string> args{program, "--log=xbt_cfg.thres:warning", "--cfg=network/model:CM02",
                                "--cfg=network/crosstraffic:0", "--cfg=network/TCP-gamma:0"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(args.size());
  return std::make_unique<simgrid::s4u::Engine>(&argc, argv.data());
}

}  // namespace uavsim::bench
