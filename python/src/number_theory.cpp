// Bindings of dlp/'s free functions with Python ints of any size: primality, primes
// (any, safe, smooth p−1), generators, discrete logs, the concept f_s and its sampler.
// Long computations release the GIL.
#include <fmt/format.h>

#include <optional>
#include <string>

#include "common.hpp"
#include "pqrl/core/random.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/primality.hpp"
#include "pqrl/dlp/primes.hpp"

namespace pqrl::python {

namespace {

py::list factorization_list(const dlp::Factorization& f) {
  py::list out;
  for (const auto& pp : f) out.append(py::make_tuple(to_python_int(pp.prime), pp.exponent));
  return out;
}

}  // namespace

void bind_number_theory(py::module_& m) {
  m.def(
      "isprime",
      [](const dlp::BigInt& n) {
        py::gil_scoped_release release;
        return dlp::is_prime(n);
      },
      py::arg("n"), "Whether n is prime (BPSW: strong base-2 and strong Lucas tests).");
  m.def(
      "prime",
      [](long bits, bool safe, std::optional<std::uint64_t> smooth, std::uint64_t seed) {
        if (safe && smooth)
          throw py::value_error("prime: give safe=True or smooth=BOUND, not both");
        Rng rng(seed);
        dlp::BigInt p;
        std::optional<dlp::Factorization> f;
        {
          py::gil_scoped_release release;
          if (safe) {
            auto r = dlp::random_safe_prime(bits, rng);
            p = r.p;
            f = r.p_minus_1;
          } else if (smooth) {
            auto r = dlp::random_smooth_prime(bits, *smooth, rng);
            p = r.p;
            f = r.p_minus_1;
          } else {
            p = dlp::random_prime(bits, rng);
          }
        }
        return py::make_tuple(to_python_int(p),
                              f ? py::object(factorization_list(*f)) : py::none());
      },
      py::arg("bits"), py::arg("safe"), py::arg("smooth"), py::arg("seed"));
  m.def(
      "generator",
      [](const dlp::BigInt& p, std::optional<std::uint64_t> seed) {
        dlp::BigInt g;
        {
          py::gil_scoped_release release;
          const dlp::Group group(p);
          if (seed) {
            Rng rng(*seed);
            g = group.random_generator(rng);
          } else {
            g = group.smallest_generator();
          }
        }
        return g;
      },
      py::arg("p"), py::arg("seed"));
  m.def(
      "dlog",
      [](const dlp::BigInt& p, const dlp::BigInt& g, const dlp::BigInt& x,
         const std::string& method, std::uint64_t seed) {
        const dlp::DlogMethod m = dlp::parse_dlog_method(method);
        py::gil_scoped_release release;
        const dlp::Group group(p);
        return dlp::dlog(group, g, x, m, seed);
      },
      py::arg("p"), py::arg("g"), py::arg("x"), py::arg("method"), py::arg("seed"));
  m.def(
      "label",
      [](const dlp::BigInt& p, const dlp::BigInt& g, const dlp::BigInt& s, const dlp::BigInt& x) {
        py::gil_scoped_release release;
        const dlp::Concept target(dlp::Group(p), g, s);
        return target.label(x);
      },
      py::arg("p"), py::arg("g"), py::arg("s"), py::arg("x"));
  m.def(
      "random_below",
      [](const dlp::BigInt& n, std::uint64_t seed) {
        Rng rng(seed);
        return dlp::random_below(rng, n);
      },
      py::arg("n"), py::arg("seed"), "A uniform integer in [0, n) drawn from Rng(seed).");
  m.def(
      "sample_labelled_points",
      [](const dlp::BigInt& p, const dlp::BigInt& g, const dlp::BigInt& s, long count,
         std::uint64_t seed) {
        if (count < 0) throw py::value_error(fmt::format("sample: count {} (need >= 0)", count));
        const dlp::Concept target(dlp::Group(p), g, s);
        Rng rng(seed);
        py::list xs, labels, logs;
        for (long i = 0; i < count; ++i) {
          const auto sample = dlp::sample_labelled_point(target, rng);
          xs.append(to_python_int(sample.point.x));
          labels.append(sample.point.label);
          logs.append(to_python_int(sample.log.y));
        }
        return py::make_tuple(xs, labels, logs);
      },
      py::arg("p"), py::arg("g"), py::arg("s"), py::arg("count"), py::arg("seed"));
}

}  // namespace pqrl::python
