// SPDX-License-Identifier: Apache-2.0
// HybridDistribution: factor sums, and every M-step gradient against central differences.
#include <catch2/catch.hpp>

#include <hympo/distributions/hybrid.hpp>

#include "finite_diff.hpp"
#include "tolerance.hpp"

using namespace hympo;
using Space = HybridSpace<Continuous<2>, Categorical<3>, Categorical<2>>;
using Dist = HybridDistribution<Space, double>;
using Grad = DistributionGrad<Space, double>;
using Mat = MatrixXT<double>;

namespace {
Dist random_dist(Index states, Rng& rng) {
  Dist d(states, 1e-3);
  for (Index b = 0; b < states; ++b) {
    for (Index i = 0; i < 2; ++i) {
      d.mean(i, b) = rng.uniform(-1, 1);
      d.std_raw(i, b) = rng.uniform(-1, 1);
    }
    for (Index r = 0; r < 5; ++r) d.logits(r, b) = rng.uniform(-2, 2);
  }
  d.update();
  return d;
}

// Flattened views of the three parameter blocks, so one FD loop covers them all.
struct Block {
  const char* name;
  Mat Dist::*param;
  Mat Grad::*grad;
};
const Block blocks[] = {{"mean", &Dist::mean, &Grad::mean},
                        {"std_raw", &Dist::std_raw, &Grad::std_raw},
                        {"logits", &Dist::logits, &Grad::logits}};

void check_against_fd(Dist& cur, const Grad& g, const std::function<double()>& f) {
  for (const auto& blk : blocks) {
    Mat& p = cur.*(blk.param);
    Eigen::Map<VectorXT<double>> flat(p.data(), p.size());
    VectorXT<double> x = flat;
    auto fx = [&] {
      flat = x;
      cur.update();
      return f();
    };
    const VectorXT<double> fd = test::numeric_gradient<VectorXT<double>>(fx, x);
    flat = x;
    cur.update();
    const Mat& an = g.*(blk.grad);
    const Eigen::Map<const VectorXT<double>> an_flat(an.data(), an.size());
    INFO("block " << blk.name);
    CHECK(test::relative_error(an_flat, fd) < 1e-5);
  }
}
}  // namespace

TEST_CASE("log_prob and entropy are the sums of the factors", "[hybrid]") {
  Rng rng(1);
  Dist d = random_dist(3, rng);
  ActionBatch<Space, double> a;
  d.sample(rng, 4, a);
  RowVectorXT<double> lp, lg(12), lc(12), h, hg(3), hc(3);
  d.log_prob(a, 4, lp);
  gaussian::log_prob(d.mean, d.std, a.continuous, 4, lg, false);
  categorical::log_prob(d.log_probs, logits_offsets<Space>, a.discrete, 4, lc, false);
  CHECK((lp - lg - lc).cwiseAbs().maxCoeff() < 1e-12);
  d.entropy(h);
  gaussian::entropy(d.std, hg, false);
  categorical::entropy(d.log_probs, hc, false);
  CHECK((h - hg - hc).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("mode is the mean and the argmax", "[hybrid]") {
  Rng rng(2);
  Dist d = random_dist(2, rng);
  d.logits.col(1) << 0, 5, 1, 3, -3;
  d.update();
  ActionBatch<Space, double> m;
  d.mode(m);
  CHECK(m.continuous == d.mean);
  CHECK(m.discrete(0, 1) == 1);
  CHECK(m.discrete(1, 1) == 0);
}

TEST_CASE("std = softplus(std_raw) + min_std", "[hybrid]") {
  Rng rng(3);
  Dist d = random_dist(2, rng);
  CHECK_THAT(d.std(1, 1), tol::near(std::log1p(std::exp(d.std_raw(1, 1))) + 1e-3));
}

TEST_CASE("weighted log-likelihood gradients match central differences", "[hybrid][gradient]") {
  Rng rng(4);
  const int n = 5;
  Dist old = random_dist(3, rng);
  Dist cur = random_dist(3, rng);
  ActionBatch<Space, double> a;
  old.sample(rng, n, a);
  RowVectorXT<double> w(3 * n);
  for (Index c = 0; c < w.size(); ++c) w(c) = rng.uniform(0.01, 1.0);
  const double scale = -0.37;
  Grad g;
  g.resize(3);
  g.set_zero();
  weighted_log_likelihood(old, cur, a, n, w, scale, g);
  chain_std_raw(cur, g);
  auto f = [&] {
    Grad dummy;
    dummy.resize(3);
    dummy.set_zero();
    const auto v = weighted_log_likelihood(old, cur, a, n, w, 1.0, dummy);
    return scale * (v.mean + v.std + v.categorical);
  };
  check_against_fd(cur, g, f);
}

TEST_CASE("weighted log-likelihood values are the weighted log-densities", "[hybrid]") {
  Rng rng(5);
  const int n = 3;
  Dist old = random_dist(2, rng), cur = random_dist(2, rng);
  ActionBatch<Space, double> a;
  old.sample(rng, n, a);
  RowVectorXT<double> w = RowVectorXT<double>::Constant(2 * n, 0.5);
  Grad g;
  g.resize(2);
  g.set_zero();
  const auto v = weighted_log_likelihood(old, cur, a, n, w, 1.0, g);
  // With cur's mean and old's std, the "mean" term is the log-density under N(mu, sigma_old).
  Dist mix = old;
  mix.mean = cur.mean;
  RowVectorXT<double> lg(2 * n);
  gaussian::log_prob(mix.mean, mix.std, a.continuous, n, lg, false);
  CHECK_THAT(v.mean, tol::near((0.5 * lg).sum()));
  RowVectorXT<double> lc(2 * n);
  categorical::log_prob(cur.log_probs, logits_offsets<Space>, a.discrete, n, lc, false);
  CHECK_THAT(v.categorical, tol::near((0.5 * lc).sum()));
}

TEST_CASE("KL gradients (mean, std, categorical) match central differences", "[hybrid][gradient]") {
  Rng rng(6);
  Dist old = random_dist(4, rng);
  Dist cur = random_dist(4, rng);
  VectorXT<double> cm(2), cs(2), cd(2);
  cm << 0.7, 1.9;
  cs << 2.5, 0.3;
  cd << 1.1, 0.4;
  Grad g;
  g.resize(4);
  g.set_zero();
  accumulate_kl_mean_grad(old, cur, cm, g);
  accumulate_kl_std_grad(old, cur, cs, g);
  accumulate_kl_categorical_grad(old, cur, cd, g);
  chain_std_raw(cur, g);
  auto f = [&] {
    Mat km, ks, kd;
    kl_mean(old, cur, km);
    kl_std(old, cur, ks);
    kl_categorical(old, cur, kd);
    return (cm.transpose() * km.rowwise().sum() + cs.transpose() * ks.rowwise().sum() +
            cd.transpose() * kd.rowwise().sum())(0, 0);
  };
  check_against_fd(cur, g, f);
}

TEST_CASE("KLs vanish at the old distribution and are positive elsewhere", "[hybrid]") {
  Rng rng(7);
  Dist old = random_dist(3, rng), cur = random_dist(3, rng);
  Mat km, ks, kd;
  kl_mean(old, old, km);
  kl_std(old, old, ks);
  kl_categorical(old, old, kd);
  CHECK(km.cwiseAbs().maxCoeff() < 1e-15);
  CHECK(ks.cwiseAbs().maxCoeff() < 1e-15);
  CHECK(kd.cwiseAbs().maxCoeff() < 1e-15);
  kl_mean(old, cur, km);
  kl_std(old, cur, ks);
  kl_categorical(old, cur, kd);
  CHECK(km.minCoeff() > 0);
  CHECK(ks.minCoeff() > 0);
  CHECK(kd.minCoeff() > 0);
}

TEMPLATE_TEST_CASE("float and double instantiations sample the same actions", "[hybrid]", float, double) {
  HybridDistribution<Space, TestType> d(2, TestType(1e-3));
  d.mean << 0.1, 0.2, -0.3, 0.4;
  d.std_raw.setZero();
  d.logits.setZero();
  d.update();
  Rng r1(8);
  ActionBatch<Space, TestType> a;
  d.sample(r1, 6, a);
  HybridDistribution<Space, double> dd(2, 1e-3);
  dd.mean = d.mean.template cast<double>();
  dd.std_raw.setZero();
  dd.logits.setZero();
  dd.update();
  Rng r2(8);
  ActionBatch<Space, double> b;
  dd.sample(r2, 6, b);
  CHECK((a.continuous.template cast<double>() - b.continuous).cwiseAbs().maxCoeff() < 1e-5);
  CHECK(a.discrete == b.discrete);
  RowVectorXT<TestType> lp;
  d.log_prob(a, 6, lp);
  CHECK(lp.allFinite());
}

TEST_CASE("pure-continuous and pure-discrete spaces compile the other part away", "[hybrid]") {
  HybridDistribution<Continuous<3>, double> c(2);
  c.mean.setZero();
  c.std_raw.setZero();
  c.update();
  Rng rng(9);
  ActionBatch<Continuous<3>, double> ac;
  c.sample(rng, 4, ac);
  RowVectorXT<double> lp;
  c.log_prob(ac, 4, lp);
  CHECK(lp.size() == 8);
  HybridDistribution<HybridSpace<Categorical<4>, Categorical<2>>, double> d(3);
  d.logits.setZero();
  d.update();
  ActionBatch<HybridSpace<Categorical<4>, Categorical<2>>, double> ad;
  d.sample(rng, 2, ad);
  d.log_prob(ad, 2, lp);
  CHECK(lp.size() == 6);
  CHECK_THAT(lp(0), tol::near(std::log(0.25) + std::log(0.5)));
}

TEST_CASE("wrong action counts raise DimensionError naming the argument", "[hybrid]") {
  Rng rng(10);
  Dist d = random_dist(2, rng);
  ActionBatch<Space, double> a(3);
  RowVectorXT<double> lp;
  CHECK_THROWS_WITH(d.log_prob(a, 2, lp), Catch::Contains("actions (columns) has 3, expected 4"));
}
