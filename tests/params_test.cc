// ParamSet: typed, range-checked parameters from YAML and key=value.
#include "common/params.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/config_check.h"
#include "drivers/files/params_yaml.h"

namespace galio {
namespace {

struct Inner {
  double rate_hz = 10;
  Eigen::Vector3d offset_m = Eigen::Vector3d(1, 2, 3);
  template <class V>
  void VisitParams(V& v) {
    v.Double("rate_hz", &rate_hz, "Hz", 1, 100, "a rate");
    v.Vec3("offset_m", &offset_m, "m", "an offset");
  }
};

struct Outer {
  int count = 3;
  bool on = false;
  std::string mode = "a";
  Inner inner;
  template <class V>
  void VisitParams(V& v) {
    v.Int("count", &count, "", 0, 10, "a count");
    v.Bool("on", &on, "a switch");
    v.String("mode", &mode, {"a", "b"}, "a mode");
    v.Group("inner", &inner);
  }
};

enum class Shape { kRound, kSquare, kFlat };

struct WithEnum {
  Shape shape = Shape::kSquare;
  Inner inner;
  template <class V>
  void VisitParams(V& v) {
    v.Enum("shape", &shape,
           {{"round", Shape::kRound}, {"square", Shape::kSquare}, {"flat", Shape::kFlat}},
           "a shape");
    v.Group("inner", &inner);
  }
};

TEST(Params, SetsNestedValues) {
  Outer o;
  ParamSet p = ParamSet::Of(&o);
  p.SetAssignment("inner.rate_hz=42.5");
  p.Set("count", "7");
  p.Set("on", "true");
  p.Set("mode", "b");
  p.Set("inner.offset_m", "[0.5, -1, 2]");
  EXPECT_DOUBLE_EQ(o.inner.rate_hz, 42.5);
  EXPECT_EQ(o.count, 7);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.mode, "b");
  EXPECT_DOUBLE_EQ(o.inner.offset_m.y(), -1.0);
}

TEST(Params, SetsOneComponentOfAVectorKeepingTheOthers) {
  Outer o;
  ParamSet p = ParamSet::Of(&o);
  p.Set("inner.offset_m.y", "0.125");
  p.SetAssignment("inner.offset_m.z=-7.5");
  EXPECT_DOUBLE_EQ(o.inner.offset_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(o.inner.offset_m.y(), 0.125);
  EXPECT_DOUBLE_EQ(o.inner.offset_m.z(), -7.5);
  EXPECT_THROW(p.Set("inner.offset_m.w", "1"), ConfigError);
  EXPECT_THROW(p.Set("inner.rate_hz.x", "1"), ConfigError);
  EXPECT_THROW(p.Set("inner.offset_m.x", "abc"), ConfigError);
}

TEST(Params, RejectsBadInputNamingTheKey) {
  Outer o;
  ParamSet p = ParamSet::Of(&o);
  auto message = [&](const std::string& a) {
    try {
      p.SetAssignment(a);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("inner.nope=1").find("inner.nope"), std::string::npos);
  EXPECT_NE(message("inner.rate_hz=1000").find("out of range"), std::string::npos);
  EXPECT_NE(message("inner.rate_hz=-5").find("inner.rate_hz"), std::string::npos);
  EXPECT_NE(message("count=2.5").find("not an integer"), std::string::npos);
  EXPECT_NE(message("mode=c").find("not one of"), std::string::npos);
  EXPECT_NE(message("inner.offset_m=1,2").find("3 numbers"), std::string::npos);
  EXPECT_NE(message("inner.rate_hz=abc").find("not a number"), std::string::npos);
  EXPECT_NE(message("novalue").find("key=value"), std::string::npos);
  EXPECT_DOUBLE_EQ(o.inner.rate_hz, 10.0);  // nothing changed by failed assignments
}

TEST(Params, YamlRoundTrip) {
  Outer o;
  ParamSet p = ParamSet::Of(&o);
  ApplyYaml(YAML::Load("count: 4\ninner:\n  rate_hz: 20\n  offset_m: [3, 2, 1]\n"), "test.yaml",
            &p);
  EXPECT_EQ(o.count, 4);
  EXPECT_DOUBLE_EQ(o.inner.offset_m.x(), 3.0);
  Outer copy;
  ParamSet q = ParamSet::Of(&copy);
  ApplyYaml(ParamsToYaml(p), "dump", &q);
  EXPECT_EQ(copy.count, 4);
  EXPECT_DOUBLE_EQ(copy.inner.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(copy.inner.offset_m.z(), 1.0);
}

TEST(Params, YamlUnknownKeyNamesFileAndKey) {
  Outer o;
  ParamSet p = ParamSet::Of(&o);
  try {
    ApplyYaml(YAML::Load("inner:\n  rat_hz: 20\n"), "my.yaml", &p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("my.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("inner.rat_hz"), std::string::npos);
  }
}

TEST(Params, EnumParsesItsNames) {
  WithEnum w;
  ParamSet p = ParamSet::Of(&w);
  EXPECT_EQ(p.Get("shape"), "square");
  p.Set("shape", " flat ");
  EXPECT_EQ(w.shape, Shape::kFlat);
  p.SetAssignment("shape=round");
  EXPECT_EQ(w.shape, Shape::kRound);
  EXPECT_EQ(p.Get("shape"), "round");
}

TEST(Params, EnumBadNameNamesKeyValueAndChoices) {
  WithEnum w;
  ParamSet p = ParamSet::Of(&w);
  try {
    p.SetAssignment("shape=oval");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "parameter 'shape': 'oval' is not one of round|square|flat");
  }
  EXPECT_THROW(p.Set("shape", "Round"), ConfigError);  // names are case-sensitive
  EXPECT_THROW(p.Set("shape", ""), ConfigError);
  EXPECT_EQ(w.shape, Shape::kSquare);  // nothing changed by failed assignments
}

// The same parameter as WithEnum's shape, registered as a string with choices.
struct ShapeAsString {
  std::string shape = "square";
  template <class V>
  void VisitParams(V& v) {
    v.String("shape", &shape, {"round", "square", "flat"}, "a shape");
  }
};

TEST(Params, EnumDescribesLikeAStringWithChoices) {
  ShapeAsString s;
  const std::string line = "shape = square  round|square|flat  a shape\n";
  EXPECT_EQ(ParamSet::Of(&s).Describe(), line);
  WithEnum w;
  const std::string described = ParamSet::Of(&w).Describe();
  EXPECT_EQ(described.substr(described.size() - line.size()), line);  // "shape" sorts last
}

TEST(Params, EnumYamlRoundTrip) {
  WithEnum w;
  ParamSet p = ParamSet::Of(&w);
  ApplyYaml(YAML::Load("shape: flat\ninner:\n  rate_hz: 20\n"), "test.yaml", &p);
  EXPECT_EQ(w.shape, Shape::kFlat);
  WithEnum copy;
  ParamSet q = ParamSet::Of(&copy);
  ApplyYaml(ParamsToYaml(p), "dump", &q);
  EXPECT_EQ(copy.shape, Shape::kFlat);
  EXPECT_EQ(q.Describe(), p.Describe());
  try {
    ApplyYaml(YAML::Load("shape: oval\n"), "my.yaml", &q);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("my.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'oval' is not one of round|square|flat"),
              std::string::npos);
  }
}

TEST(Params, EnumValueOutsideTheChoicesFailsTheRangeCheck) {
  WithEnum w;
  w.shape = static_cast<Shape>(9);
  const ParamSet p = ParamSet::Of(&w);
  EXPECT_EQ(p.Get("shape"), "9");
  EXPECT_THROW(CheckConfigRanges(w, "WithEnum"), ConfigError);
  w.shape = Shape::kRound;
  EXPECT_NO_THROW(CheckConfigRanges(w, "WithEnum"));
}

}  // namespace
}  // namespace galio
