#include "sweep/sampling/sample.h"

#include "core/model/counter_rng.h"
#include "core/model/outcome.h"
#include "sweep/sampling/binomial.h"
#include "sweep/sampling/sobol.h"

namespace reinit {

Json SampleSpec::to_json() const {
  return {{"n", n}, {"seed", seed}, {"method", method == SampleMethod::sobol ? "sobol" : "random"}};
}

double sample_unit(const SampleSpec& s, size_t i, size_t entry) {
  const auto seed = static_cast<std::uint64_t>(s.seed);
  if (s.method == SampleMethod::sobol) return sobol_unit(i, static_cast<int>(entry), seed);
  return unit_open(counter_u64(seed, entry, i));
}

SampleSpec sample_spec_from_echo(const Json& echo) {
  const Json& s = echo.at("sample");
  SampleSpec out;
  out.n = s.at("n").get<int>();
  out.seed = s.at("seed").get<int>();
  out.method = s.at("method").get<std::string>() == "sobol" ? SampleMethod::sobol : SampleMethod::random;
  return out;
}

std::vector<SampledAxis> sampled_axes_from_echo(const Json& echo) {
  std::vector<SampledAxis> out;
  const Json& axes = echo.at("axes");
  long last_group = -1;
  size_t entry = 0;
  for (size_t k = 0; k < axes.size(); ++k) {
    const Json& a = axes[k];
    const std::string where = "config.axes[" + std::to_string(k) + "]";
    SampledAxis s;
    const long group = a.contains("group") ? a["group"].get<long>() : -1;
    if (k > 0 && !(group >= 0 && group == last_group)) ++entry;  // a new entry: not the group's next path
    last_group = group;
    s.entry = entry;
    if (group >= 0) {
      s.column = a.at("points").get<std::vector<double>>();
      s.dist.kind = AxisDistribution::points;
      s.dist.count = s.column.size();
    } else {
      s.dist = distribution_from_json(a, where);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<double> draw_values(const SampleSpec& s, const SampledAxis& a) {
  std::vector<double> v(static_cast<size_t>(s.n));
  for (size_t i = 0; i < v.size(); ++i) {
    const double u = sample_unit(s, i, a.entry);
    v[i] = a.dist.kind == AxisDistribution::points ? a.column[a.dist.index(u)] : a.dist.value(u);
  }
  return v;
}

Json map_axes_of(const Json& echo) {
  if (!echo.contains("sample")) return echo.at("axes");
  Json axes = echo.at("axes");
  const SampleSpec s = sample_spec_from_echo(echo);
  const std::vector<SampledAxis> sa = sampled_axes_from_echo(echo);
  for (size_t k = 0; k < sa.size(); ++k) axes[k]["values"] = draw_values(s, sa[k]);
  return axes;
}

MapLayout map_layout(const Json& axes, bool sampled, const std::string& file) {
  MapLayout m;
  m.sampled = sampled;
  std::vector<long> group_dim;  // by group number
  for (size_t k = 0; k < axes.size(); ++k) {
    const Json& a = axes[k];
    const std::string where = "axes[" + std::to_string(k) + "]";
    if (!a.is_object() || !a.contains("values") || !a["values"].is_array())
      throw ConfigError(file, where + ".values: missing or not an array");
    const size_t len = a["values"].size();
    const bool grouped = a.contains("group");
    if (grouped && !(a["group"].is_number_unsigned() && a["group"].get<size_t>() <= axes.size()))
      throw ConfigError(file, where + ".group: not a group number, got " + a["group"].dump());
    const size_t g = grouped ? a["group"].get<size_t>() : 0;
    if (grouped && g >= group_dim.size()) group_dim.resize(g + 1, -1);
    if (sampled) {
      if (k == 0) m.shape.push_back(len);
      m.dim.push_back(0);
    } else if (grouped && group_dim[g] >= 0) {
      m.dim.push_back(static_cast<size_t>(group_dim[g]));
    } else {
      if (grouped) group_dim[g] = static_cast<long>(m.shape.size());
      m.dim.push_back(m.shape.size());
      m.shape.push_back(len);
    }
    if (len != m.shape[m.dim.back()])
      throw ConfigError(file, where + ".values: " + std::to_string(len) + " values where its " +
                                  (sampled ? "sample has " : "group has ") + std::to_string(m.shape[m.dim.back()]));
  }
  return m;
}

size_t MapLayout::cells() const {
  size_t n = 1;
  for (size_t s : shape) n *= s;
  return n;
}

size_t MapLayout::index(size_t k, size_t i) const {
  if (sampled) return i;
  for (size_t d = shape.size(); d-- > dim[k] + 1;) i /= shape[d];
  return i % shape[dim[k]];
}

Json basin_stability(const Json& outcomes) {
  std::vector<size_t> count(static_cast<size_t>(kOutcomeCount), 0);
  for (const Json& o : outcomes) {
    OutcomeClass c;
    if (o.is_string() && outcome_from_name(o.get<std::string>(), c)) ++count[static_cast<size_t>(c)];
  }
  return basin_stability_of(count);
}

Json basin_stability_of(const std::vector<size_t>& count) {
  size_t n = 0;
  for (size_t c : count) n += c;
  Json out = {{"n", n}};
  for (size_t k = 0; k < count.size(); ++k) {
    const double f = n ? static_cast<double>(count[k]) / static_cast<double>(n) : 0.0;
    const auto ci = n ? wilson_interval(count[k], n) : std::pair<double, double>{0.0, 1.0};
    out[kOutcomes[k].name] = {{"fraction", f}, {"ci95", {ci.first, ci.second}}, {"count", count[k]}};
  }
  return out;
}

}  // namespace reinit
