// Each integrator's family, order and refinement knob, as integrator_traits() reports them,
// against the orders the schemes are known to have (for ARKODE: SUNDIALS 6.4's "Butcher
// tables" documentation, one row per DIRK table ARKodeButcherTable_LoadDIRKByName accepts).

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "solvers/integrator_traits.hpp"

namespace monovbi {
namespace {

IntegratorOptions options_for(const std::string& name) {
  IntegratorOptions options;
  options.name = name;
  return options;
}

void expect_fixed_step(const IntegratorTraits& t, int order, double IntegratorOptions::*step) {
  EXPECT_EQ(t.family, IntegratorFamily::fixed_step);
  EXPECT_EQ(t.knob, Refinement::step);
  EXPECT_EQ(t.order, order);
  EXPECT_EQ(t.step, step);
}

void expect_adaptive(const IntegratorTraits& t, int order) {
  EXPECT_EQ(t.family, IntegratorFamily::adaptive);
  EXPECT_EQ(t.knob, Refinement::tolerance);
  EXPECT_EQ(t.order, order);
  EXPECT_EQ(t.step, nullptr);
  EXPECT_FALSE(t.iterates_coupling);
}

TEST(IntegratorTraits, NewmarkFamilyIsSecondOrderAtGammaOneHalf) {
  for (const char* name : {"newmark", "newmark-staggered"}) {
    IntegratorOptions options = options_for(name);
    expect_fixed_step(integrator_traits(options), 2, &IntegratorOptions::dt);
    options.gamma = 0.6;  // numerical damping costs an order
    EXPECT_EQ(integrator_traits(options).order, 1) << name;
  }
  EXPECT_FALSE(integrator_traits(options_for("newmark")).iterates_coupling);
  EXPECT_TRUE(integrator_traits(options_for("newmark-staggered")).iterates_coupling);
}

TEST(IntegratorTraits, GeneralizedAlphaIsSecondOrderAtEveryRhoInf) {
  IntegratorOptions options = options_for("generalized-alpha");
  for (double rho_inf : {0.0, 0.5, 0.8, 1.0}) {
    options.rho_inf = rho_inf;
    expect_fixed_step(integrator_traits(options), 2, &IntegratorOptions::dt);
    EXPECT_FALSE(integrator_traits(options).iterates_coupling);
  }
}

TEST(IntegratorTraits, IdaAdaptsUpToItsHighestBdfOrder) {
  IntegratorOptions options = options_for("ida");
  expect_adaptive(integrator_traits(options), 5);
  options.max_order = 3;
  expect_adaptive(integrator_traits(options), 3);
}

struct KnownTable {
  const char* name;
  int order;
};

// SUNDIALS 6.4 names a table NAME_S_P_Q (stages, embedding order, method order); the orders
// here are the documented method orders, not read from the names.
constexpr KnownTable kDirkTables[] = {
    {"ARKODE_SDIRK_2_1_2", 2},          {"ARKODE_BILLINGTON_3_3_2", 2},
    {"ARKODE_TRBDF2_3_3_2", 2},         {"ARKODE_KVAERNO_4_2_3", 3},
    {"ARKODE_ARK324L2SA_DIRK_4_2_3", 3}, {"ARKODE_CASH_5_2_4", 4},
    {"ARKODE_CASH_5_3_4", 4},           {"ARKODE_SDIRK_5_3_4", 4},
    {"ARKODE_KVAERNO_5_3_4", 4},        {"ARKODE_ARK436L2SA_DIRK_6_3_4", 4},
    {"ARKODE_KVAERNO_7_4_5", 5},        {"ARKODE_ARK548L2SA_DIRK_8_4_5", 5},
    {"ARKODE_ARK437L2SA_DIRK_7_3_4", 4}, {"ARKODE_ARK548L2SAb_DIRK_8_4_5", 5},
    {"ARKODE_ESDIRK324L2SA_4_2_3", 3},  {"ARKODE_ESDIRK325L2SA_5_2_3", 3},
    {"ARKODE_ESDIRK32I5L2SA_5_2_3", 3}, {"ARKODE_ESDIRK436L2SA_6_3_4", 4},
    {"ARKODE_ESDIRK43I6L2SA_6_3_4", 4}, {"ARKODE_QESDIRK436L2SA_6_3_4", 4},
    {"ARKODE_ESDIRK437L2SA_7_3_4", 4},  {"ARKODE_ESDIRK547L2SA_7_4_5", 5},
    {"ARKODE_ESDIRK547L2SA2_7_4_5", 5},
};

TEST(IntegratorTraits, ArkodeReportsEachDirkTablesOrder) {
  IntegratorOptions options = options_for("arkode");
  for (const KnownTable& table : kDirkTables) {
    SCOPED_TRACE(table.name);
    options.table = table.name;
    options.fixed_step = 0.0;
    expect_adaptive(integrator_traits(options), table.order);
    options.fixed_step = 1e-3;
    expect_fixed_step(integrator_traits(options), table.order, &IntegratorOptions::fixed_step);
  }
}

TEST(IntegratorTraits, ArkodeTrapezoidIsSecondOrder) {
  IntegratorOptions options = options_for("arkode");
  options.table = "trapezoid";
  options.fixed_step = 1e-3;
  expect_fixed_step(integrator_traits(options), 2, &IntegratorOptions::fixed_step);
}

TEST(IntegratorTraits, EveryNamedIntegratorHasTraits) {
  for (const std::string& name : integrator_names()) EXPECT_NO_THROW((void)integrator_traits(options_for(name))) << name;
}

TEST(IntegratorTraits, UnknownNameOrTableIsRefused) {
  EXPECT_THROW((void)integrator_traits(options_for("runge-kutta")), std::invalid_argument);
  EXPECT_THROW((void)integrator_traits(options_for("")), std::invalid_argument);
  IntegratorOptions options = options_for("arkode");
  options.table = "ARKODE_SDIRK_2_1_9";  // a suffix naming an order is not a table
  EXPECT_THROW((void)integrator_traits(options), std::invalid_argument);
}

}  // namespace
}  // namespace monovbi
