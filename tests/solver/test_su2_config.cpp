#include "hymesh/su2_config.hpp"

#include <gtest/gtest.h>

#include "hymesh/error.hpp"

using namespace hymesh;

namespace {

const char* kFlow = R"([flow]
mach = 0.7
alpha_deg = 2.5
flux = "hllc"
order = 2
limiter = "venkatakrishnan"
chord = 2.0
moment_center = [0.5, 0.1]
[flow.boundary.wall]
type = "slip_wall"
[flow.boundary.far]
type = "farfield"
[flow.boundary.mid]
type = "symmetry"
)";

std::string error_of(const std::string& flow_text, const std::vector<std::string>& markers) {
  try {
    su2_configuration(parse_flow_config(flow_text, "case.toml"), markers, "m.su2");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Su2Config, MarkersFlowAndReferenceFromTheCase) {
  const std::string c = su2_configuration(parse_flow_config(kFlow, "case.toml"), {"far", "wall", "mid"}, "m.su2");
  for (const char* line : {"MACH_NUMBER= 0.7\n", "AOA= 2.5\n", "MARKER_EULER= ( wall )\n", "MARKER_FAR= ( far )\n",
                           "MARKER_SYM= ( mid )\n", "MARKER_MONITORING= ( wall )\n", "CONV_NUM_METHOD_FLOW= HLLC\n",
                           "MUSCL_FLOW= YES\n", "SLOPE_LIMITER_FLOW= VENKATAKRISHNAN\n", "REF_LENGTH= 2\n",
                           "REF_ORIGIN_MOMENT_X= 0.5\n", "REF_ORIGIN_MOMENT_Y= 0.1\n", "MESH_FILENAME= m.su2\n"})
    EXPECT_NE(c.find(line), std::string::npos) << line << " missing from\n" << c;
}

TEST(Su2Config, FirstOrderHasNoReconstruction) {
  std::string flow = kFlow;
  flow.replace(flow.find("order = 2"), 9, "order = 1");
  const std::string c = su2_configuration(parse_flow_config(flow, "case.toml"), {"far", "wall", "mid"}, "m.su2");
  EXPECT_NE(c.find("MUSCL_FLOW= NO\n"), std::string::npos) << c;
  EXPECT_EQ(c.find("SLOPE_LIMITER_FLOW"), std::string::npos) << c;
}

TEST(Su2Config, MarkersMustMatchBothWays) {
  const std::string missing = error_of(kFlow, {"far", "wall", "mid", "inlet"});
  EXPECT_NE(missing.find("the mesh's marker 'inlet' has no [flow.boundary.inlet] entry"), std::string::npos)
      << missing;
  const std::string extra = error_of(kFlow, {"far", "wall"});
  EXPECT_NE(extra.find("[flow.boundary.mid]: the mesh has no marker 'mid'"), std::string::npos) << extra;
}

TEST(Su2Config, KindsWithoutAnSu2CounterpartAreRefused) {
  const std::string flow = R"([flow]
mach = 3.0
[flow.boundary.inflow]
type = "supersonic_inflow"
[flow.boundary.wall]
type = "slip_wall"
)";
  const std::string e = error_of(flow, {"inflow", "wall"});
  EXPECT_NE(e.find("[flow.boundary.inflow]: type 'supersonic_inflow' has no SU2 counterpart"), std::string::npos)
      << e;
}
