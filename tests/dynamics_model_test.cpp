// Unit tests of the dynamic system's models: node battery death, the data buffer, priorities from
// residual energy, the UAV battery. No SimGrid.

#include <gtest/gtest.h>

#include "uavsim/model/battery.hpp"
#include "uavsim/model/data_buffer.hpp"
#include "uavsim/model/priority.hpp"
#include "uavsim/model/uav_battery.hpp"

using namespace uavsim;

TEST(NodeBatteryDeath, DiesAtTheExactInstant) {
  NodeBattery battery(NodeEnergyParams{10.0, 0.5, 2.0}, 0.0);
  EXPECT_DOUBLE_EQ(battery.death_time_s(), 20.0);
  EXPECT_DOUBLE_EQ(battery.residual_j(19.0), 0.5);
  EXPECT_TRUE(battery.alive(19.999));
  EXPECT_FALSE(battery.alive(20.0));
  EXPECT_DOUBLE_EQ(battery.residual_j(25.0), 0.0);
  EXPECT_DOUBLE_EQ(battery.death_time_s(), 20.0);  // remembered once past
}

TEST(NodeBatteryDeath, ChangeOfPowerMovesTheDeath) {
  NodeBattery battery(NodeEnergyParams{10.0, 0.5, 2.0}, 0.0);
  battery.set_power(10.0, 2.0);  // 5 J left at 10 s, then 2 W: empty at 12.5 s
  EXPECT_DOUBLE_EQ(battery.death_time_s(), 12.5);
  battery.set_power(11.0, 0.5);  // 3 J left at 11 s, then 0.5 W: empty at 17 s
  EXPECT_DOUBLE_EQ(battery.death_time_s(), 17.0);
  EXPECT_DOUBLE_EQ(battery.residual_fraction(13.0), 0.2);
  battery.set_power(30.0, 2.0);  // after death: stays dead at 17 s
  EXPECT_DOUBLE_EQ(battery.death_time_s(), 17.0);
  EXPECT_EQ(battery.residual_j(31.0), 0.0);
}

TEST(NodeBatteryDeath, InitialChargeAndIdleForever) {
  NodeBattery partly(NodeEnergyParams{100.0, 0.0, 1.0, 40.0}, 5.0);
  EXPECT_DOUBLE_EQ(partly.residual_fraction(1e9), 0.4);
  EXPECT_EQ(partly.death_time_s(), NodeBattery::kNever);
  NodeBattery empty(NodeEnergyParams{100.0, 0.1, 1.0, 0.0}, 5.0);
  EXPECT_FALSE(empty.alive(5.0));
  EXPECT_EQ(empty.death_time_s(), 5.0);
}

TEST(DataBuffer, FillsOverflowsAndEmpties) {
  DataBuffer buffer(NodeDataParams{0.0, 8.0, 10.0}, 0.0);  // 1 byte/s into 10 bytes
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(5.0), 5.0);
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(15.0), 10.0);
  EXPECT_DOUBLE_EQ(buffer.lost_bytes(15.0), 5.0);
  EXPECT_DOUBLE_EQ(buffer.take(15.0), 10.0);
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(17.0), 2.0);
  buffer.put_back(17.0, 9.0);  // only 8 fit
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(17.0), 10.0);
  EXPECT_DOUBLE_EQ(buffer.lost_bytes(17.0), 6.0);
  buffer.lose_all(18.0);  // full at 18 s: one more byte overflowed first
  EXPECT_DOUBLE_EQ(buffer.lost_bytes(18.0), 17.0);
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(100.0), 0.0);
  EXPECT_DOUBLE_EQ(buffer.generated_bytes(100.0), 18.0);
}

TEST(DataBuffer, InitialDataBeyondTheBufferIsLost) {
  DataBuffer buffer(NodeDataParams{25.0, 0.0, 10.0}, 0.0);
  EXPECT_DOUBLE_EQ(buffer.buffered_bytes(0.0), 10.0);
  EXPECT_DOUBLE_EQ(buffer.lost_bytes(0.0), 15.0);
}

TEST(PriorityThresholds, QuartilesByDefault) {
  const PriorityThresholds quartiles;
  EXPECT_TRUE(quartiles.valid());
  EXPECT_EQ(quartiles.priority_of(1.0), 1);
  EXPECT_EQ(quartiles.priority_of(0.7501), 1);
  EXPECT_EQ(quartiles.priority_of(0.75), 2);
  EXPECT_EQ(quartiles.priority_of(0.51), 2);
  EXPECT_EQ(quartiles.priority_of(0.5), 3);
  EXPECT_EQ(quartiles.priority_of(0.26), 3);
  EXPECT_EQ(quartiles.priority_of(0.25), 4);
  EXPECT_EQ(quartiles.priority_of(0.0), 4);
  EXPECT_FALSE((PriorityThresholds{0.5, 0.6, 0.1}.valid()));
  EXPECT_EQ((PriorityThresholds{0.9, 0.8, 0.7}.priority_of(0.85)), 2);
}

TEST(UavBattery, KeepsTheReserve) {
  UavBattery battery(UavBatteryParams{1000.0, 100.0, 60.0});
  EXPECT_TRUE(battery.can_spend(900.0));
  EXPECT_FALSE(battery.can_spend(900.5));
  battery.spend(600.0);
  EXPECT_FALSE(battery.can_spend(301.0));
  battery.swap();
  EXPECT_DOUBLE_EQ(battery.remaining_j(), 1000.0);
  EXPECT_DOUBLE_EQ(UavBatteryParams{}.capacity_j, 235.9 * 18 * 60);
}
