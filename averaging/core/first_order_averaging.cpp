#include "averaging/core/first_order_averaging.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <stdexcept>

namespace flapbody::averaging {

namespace {

VectorEstimate zeroEstimate(int n) {
  VectorEstimate e;
  e.value = Eigen::VectorXd::Zero(n);
  e.error = Eigen::VectorXd::Zero(n);
  return e;
}

double calcSecondPrimitive(const PeriodicInput& input, double t) {
  double sum = 0;
  const double omega = input.getFrequency();
  for (int k = 1; k <= input.getHarmonicCount(); ++k) {
    const double w = k * omega;
    sum -= (input.getCosineAmplitudes()(k - 1) * std::cos(w * t) +
            input.getSineAmplitudes()(k - 1) * std::sin(w * t)) /
           (w * w);
  }
  return sum;
}

// x as its bit patterns: a key that tells -0.0 from 0.0 and orders NaNs.
std::vector<std::uint64_t> makeKey(const Eigen::VectorXd& x) {
  std::vector<std::uint64_t> key(static_cast<size_t>(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) std::memcpy(&key[i], &x(i), sizeof(double));
  return key;
}

}  // namespace

struct FirstOrderAveraging::TermCache {
  std::function<PointTerms(const Eigen::VectorXd&)> compute;
  std::map<std::vector<std::uint64_t>, PointTerms> entries;
  static constexpr size_t kMaxEntries = 1 << 14;

  const PointTerms& get(const Eigen::VectorXd& x) {
    std::vector<std::uint64_t> key = makeKey(x);
    const auto it = entries.find(key);
    if (it != entries.end()) return it->second;
    if (entries.size() >= kMaxEntries) entries.clear();
    return entries.emplace(std::move(key), compute(x)).first->second;
  }
};

AveragingMethod parseAveragingMethod(const std::string& name) {
  if (name == "exact") return AveragingMethod::Exact;
  if (name == "series") return AveragingMethod::Series;
  throw std::invalid_argument("averaging method must be 'exact' or 'series', got '" + name + "'");
}

SeriesConstruction parseSeriesConstruction(const std::string& name) {
  if (name == "one-sided") return SeriesConstruction::OneSided;
  if (name == "smoothed") return SeriesConstruction::Smoothed;
  throw std::invalid_argument("series construction must be 'one-sided' or 'smoothed', got '" +
                              name + "'");
}

std::string toString(AveragingMethod method) {
  return method == AveragingMethod::Exact ? "exact" : "series";
}

std::string toString(SeriesConstruction construction) {
  return construction == SeriesConstruction::OneSided ? "one-sided" : "smoothed";
}

double calcSecondPrimitiveAmplitude(const PeriodicInput& input) {
  const int samples = 256 * std::max(1, input.getHarmonicCount());
  const double period = input.getPeriod();
  auto size = [&input](double t) { return std::abs(calcSecondPrimitive(input, t)); };
  int best = 0;
  double best_value = -1;
  for (int i = 0; i < samples; ++i) {
    const double v = size(period * i / samples);
    if (v > best_value) {
      best_value = v;
      best = i;
    }
  }
  // Golden-section refinement of the maximum around the best sample.
  double a = period * (best - 1) / samples;
  double b = period * (best + 1) / samples;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - ratio * (b - a);
  double d = a + ratio * (b - a);
  for (int i = 0; i < 80; ++i) {
    if (size(c) > size(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - ratio * (b - a);
    d = a + ratio * (b - a);
  }
  return std::max(best_value, size(0.5 * (a + b)));
}

FirstOrderAveraging::FirstOrderAveraging(const SwitchedMechanicalSystem& sys,
                                         const PeriodicInput& input,
                                         const FirstOrderOptions& options)
    : options_(options), sys_(sys), input_(input), evaluations_(std::make_shared<long>(0)) {
  if (!sys.evaluate) throw std::invalid_argument("FirstOrderAveraging: no evaluate function");
  {
    auto counter = evaluations_;
    auto inner = sys.evaluate;
    sys_.evaluate = [counter, inner](const Eigen::VectorXd& x, const std::vector<int>& sigma,
                                     double tau, SpeedModel model) {
      ++*counter;
      return inner(x, sigma, tau, model);
    };
  }
  if (sys_.scale.size() != sys_.size()) sys_.scale = Eigen::VectorXd::Ones(sys_.size());
  if (options.method == AveragingMethod::Exact) {
    pullback_ = makePullbackSystem(sys_, options.exact_speed_model, input.getMean());
    pullback_.control_cache = options.pullback_control_cache
                                  ? options.pullback_control_cache
                                  : MechanicalPullbackSystem::makeControlCache();
  } else if (options.construction == SeriesConstruction::OneSided) {
    one_sided_ = std::make_shared<const OneSidedSeriesFields>([&] {
      OneSidedSeriesFields f = makeOneSidedSeriesFields(sys_, input, options.series, options.exact);
      if (options.control_derivative_cache) {
        f.control_derivatives = options.control_derivative_cache;
      }
      f.flow_system.control_cache = options.pullback_control_cache
                                        ? options.pullback_control_cache
                                        : MechanicalPullbackSystem::makeControlCache();
      return f;
    }());
  } else {
    if (!(options.smoothing > 0)) {
      throw std::invalid_argument(
          "FirstOrderAveraging: the smoothed construction needs n > 0 (calcDefaultSmoothing)");
    }
    smoothed_ = std::make_shared<const SmoothedSeriesFields>(
        makeSmoothedSeriesFields(sys_, input, options.smoothing, options.series));
  }
  if (!smoothed_) {
    cache_ = std::make_shared<TermCache>();
    if (one_sided_) {
      auto fields = one_sided_;
      cache_->compute = [fields](const Eigen::VectorXd& x) {
        const SeriesAverageTerms t = calcOneSidedSeriesTerms(*fields, x);
        PointTerms p;
        for (const VectorEstimate* e :
             {&t.average, &t.drift_term, &t.single_bracket_term, &t.double_bracket_term}) {
          p.fields.push_back(FieldValue{e->value, e->error});
        }
        return p;
      };
    } else {
      const MechanicalPullbackSystem sys_p = pullback_;
      const PeriodicInput in = input_;
      const ExactPullbackOptions eo = options_.exact;
      cache_->compute = [sys_p, in, eo](const Eigen::VectorXd& x) {
        const ExactPullbackResult r = calcExactPullbackAverage(sys_p, in, x, eo);
        PointTerms p;
        for (const VectorEstimate* e :
             {&r.average, &r.mean_drift_along_flow, &r.pullback_correction}) {
          p.fields.push_back(FieldValue{e->value, e->error});
        }
        return p;
      };
    }
  }
}

const FirstOrderAveraging::PointTerms& FirstOrderAveraging::getPointTerms(
    const Eigen::VectorXd& x) const {
  return cache_->get(x);
}

FirstOrderAverage FirstOrderAveraging::calcAverage(const Eigen::VectorXd& x) const {
  const long before = *evaluations_;
  const int n = sys_.size();
  FirstOrderAverage out;
  out.method = options_.method;
  out.construction = options_.construction;
  out.smoothing = smoothed_ ? options_.smoothing : 0.0;
  out.drift_term = zeroEstimate(n);
  out.single_bracket_term = zeroEstimate(n);
  out.double_bracket_term = zeroEstimate(n);
  out.mean_drift_along_flow = zeroEstimate(n);
  out.pullback_correction = zeroEstimate(n);
  if (options_.method == AveragingMethod::Exact) {
    const ExactPullbackResult r = calcExactPullbackAverage(pullback_, input_, x, options_.exact);
    out.average = r.average;
    out.mean_drift_along_flow = r.mean_drift_along_flow;
    out.pullback_correction = r.pullback_correction;
    out.quadrature_pieces = r.pieces;
    out.quadrature_nodes = r.quadrature_nodes;
    out.unconverged_pieces = r.unconverged_pieces;
  } else {
    const SeriesAverageTerms t = one_sided_ ? calcOneSidedSeriesTerms(*one_sided_, x)
                                            : calcSmoothedSeriesTerms(*smoothed_, x);
    out.average = t.average;
    out.drift_term = t.drift_term;
    out.single_bracket_term = t.single_bracket_term;
    out.double_bracket_term = t.double_bracket_term;
  }
  out.system_evaluations = *evaluations_ - before;
  out.average.field_evaluations = static_cast<int>(out.system_evaluations);
  // The flap excursion (not counted in the cost above).
  const Eigen::VectorXd y = calcControl(sys_, x);
  const double amplitude = calcSecondPrimitiveAmplitude(input_);
  for (int k : sys_.switch_u) out.flap_excursion.push_back(std::abs(y(sys_.nq + k)) * amplitude);
  return out;
}

VectorField FirstOrderAveraging::makeField() const {
  if (smoothed_) return smoothed_->series.average;
  return makeCachedField(0);
}

VectorField FirstOrderAveraging::makeCachedField(int index) const {
  auto cache = cache_;
  const int n = sys_.size();
  VectorField field = VectorField::fromFunctionWithError(
      n, [cache, index](const Eigen::VectorXd& x) { return cache->get(x).fields.at(index); });
  if (one_sided_) {
    return field.withScale(one_sided_->scale)
        .withQuadraticCoordinates(one_sided_->quadratic_coordinates);
  }
  return field.withScale(sys_.scale);
}

VectorField FirstOrderAveraging::makeTermField(int term) const {
  if (term < 0 || term > (options_.method == AveragingMethod::Exact ? 1 : 2)) {
    throw std::invalid_argument("FirstOrderAveraging::makeTermField: bad term index");
  }
  const int n = sys_.size();
  if (smoothed_) {
    const FirstOrderSeriesFields& f = smoothed_->series;
    if (term == 0) return f.biased_drift;
    const double c = term == 1 ? f.mean_primitive : f.mean_half_square_primitive;
    const VectorField& field = term == 1 ? f.single_bracket : f.double_bracket;
    return VectorField::fromFunctionWithError(
               n,
               [field, c, n](const Eigen::VectorXd& x) {
                 if (c == 0) {
                   return FieldValue{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
                 }
                 FieldValue v = field.calcValueWithError(x);
                 v.value *= c;
                 v.error *= std::abs(c);
                 return v;
               })
        .withScale(field.getScale())
        .withQuadraticCoordinates(field.getQuadraticCoordinates());
  }
  return makeCachedField(term + 1);
}

FirstOrderAverage calcFirstOrderAverage(const SwitchedMechanicalSystem& sys,
                                        const PeriodicInput& input, const Eigen::VectorXd& x,
                                        const FirstOrderOptions& options) {
  return FirstOrderAveraging(sys, input, options).calcAverage(x);
}

VectorField makeFirstOrderAverageField(const SwitchedMechanicalSystem& sys,
                                       const PeriodicInput& input,
                                       const FirstOrderOptions& options) {
  return FirstOrderAveraging(sys, input, options).makeField();
}

}  // namespace flapbody::averaging
