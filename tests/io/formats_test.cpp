#include "ird/io/formats.hpp"

#include <gtest/gtest.h>

#include "ird/io/world_file.hpp"

namespace ird {
namespace {

const std::vector<std::string> kNames{"road", "grass", "sand", "water", "lava"};
const Box kBox{Vector::Constant(5, -1.0), Vector::Constant(5, -0.05)};

TEST(Formats, WeightsRoundTripAndChecks) {
  Vector w(5);
  w << -0.1, -0.2, -0.3, -0.4, -0.5;
  EXPECT_TRUE(parse_weights(weights_json(w, kNames), "w.json", kNames, kBox) == w);
  json bad = weights_json(w, kNames);
  bad["weights"]["lava"] = 0.2;
  EXPECT_THROW(parse_weights(bad, "w.json", kNames, kBox), InputError);
  bad = weights_json(w, kNames);
  bad["format"] = "ird.proxies";
  EXPECT_THROW(parse_weights(bad, "w.json", kNames, kBox), InputError);
}

TEST(Formats, ProxiesRoundTripAndEnvironmentNamesAreChecked) {
  Vector w = Vector::Constant(5, -0.5);
  std::vector<std::string> envs{"a", "b"};
  ProxySet ind{DesignMode::kIndependent, {w, w * 0.5}};
  ProxySet back = parse_proxies(proxies_json(ind, envs, kNames), "p.json", envs, kNames, kBox);
  EXPECT_TRUE(back.proxies[1] == w * 0.5);
  ProxySet joint{DesignMode::kJoint, {w}};
  EXPECT_EQ(parse_proxies(proxies_json(joint, envs, kNames), "p.json", envs, kNames, kBox).mode, DesignMode::kJoint);
  EXPECT_THROW(parse_proxies(proxies_json(ind, envs, kNames), "p.json", {"a", "b", "c"}, kNames, kBox), InputError);
  EXPECT_THROW(parse_proxies(proxies_json(ind, envs, kNames), "p.json", {"a"}, kNames, kBox), InputError);
}

TEST(Formats, PosteriorRoundTrip) {
  SamplerResult r;
  r.posterior.chains = 2;
  r.posterior.draws = FeatureMatrix::Constant(6, 5, -0.5);
  r.posterior.draws(0, 0) = -0.9;
  r.summary.rhat = Vector::Ones(5);
  r.summary.ess = Vector::Constant(5, 6);
  json j = posterior_json(r, DesignMode::kJoint, 20, kNames);
  PosteriorFile f = parse_posterior(j, "post.json", kNames, kBox);
  EXPECT_EQ(f.mode, DesignMode::kJoint);
  EXPECT_EQ(f.beta, 20);
  EXPECT_TRUE(f.posterior.draws == r.posterior.draws);
  json wrong = j;
  wrong["features"] = {"a", "b", "c", "d", "e"};
  EXPECT_THROW(parse_posterior(wrong, "post.json", kNames, kBox), InputError);
}

}  // namespace
}  // namespace ird
