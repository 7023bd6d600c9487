#include "sagmill/rsm/model_terms.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sagmill/io/error.hpp"
#include "sagmill/rsm/design_data.hpp"

namespace sagmill::rsm {

namespace {

struct OrderNames {
  ModelOrder order;
  const char* name;   // command line and model file
  const char* title;  // Design-Expert's label
};
constexpr OrderNames kOrders[] = {{ModelOrder::linear, "linear", "Linear"},
                                  {ModelOrder::two_factor_interaction, "2fi", "2FI"},
                                  {ModelOrder::quadratic, "quadratic", "Quadratic"}};

const OrderNames& names_of(ModelOrder order) {
  for (const auto& o : kOrders) {
    if (o.order == order) return o;
  }
  throw std::logic_error("unknown ModelOrder");
}

}  // namespace

std::string order_name(ModelOrder order) {
  return names_of(order).name;
}

std::string order_title(ModelOrder order) {
  return names_of(order).title;
}

ModelOrder parse_order(const std::string& name) {
  for (const auto& o : kOrders) {
    if (name == o.name) return o.order;
  }
  throw InputError("unknown model order '" + name + "'; allowed: linear, 2fi, quadratic");
}

std::vector<Powers> model_terms(std::size_t k, ModelOrder order) {
  std::vector<Powers> terms;
  terms.emplace_back(k, 0);
  for (std::size_t i = 0; i < k; ++i) {
    Powers p(k, 0);
    p[i] = 1;
    terms.push_back(p);
  }
  if (order == ModelOrder::linear) return terms;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      Powers p(k, 0);
      p[i] = p[j] = 1;
      terms.push_back(p);
    }
  }
  if (order == ModelOrder::two_factor_interaction) return terms;
  for (std::size_t i = 0; i < k; ++i) {
    Powers p(k, 0);
    p[i] = 2;
    terms.push_back(p);
  }
  return terms;
}

int degree(const Powers& p) {
  int d = 0;
  for (const int e : p)
    d += e;
  return d;
}

std::string rsm_group(const Powers& p) {
  const int d = degree(p);
  if (d == 1) return "FO";
  if (std::find(p.begin(), p.end(), 2) != p.end()) return "PQ";
  return "TWI";
}

std::string term_key(const Powers& p, const std::vector<Factor>& factors) {
  std::string key;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == 0) continue;
    if (!key.empty()) key += '*';
    key += factors[i].name;
    if (p[i] > 1) key += "^" + std::to_string(p[i]);
  }
  return key.empty() ? "intercept" : key;
}

std::string term_letters(const Powers& p) {
  std::string s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == 0) continue;
    // A … Z, then AA, AB, … is not needed for response surfaces; beyond Z use x27 etc.
    const std::string letter =
        i < 26 ? std::string(1, static_cast<char>('A' + i)) : "x" + std::to_string(i + 1);
    s += letter;
    if (p[i] > 1) s += "^" + std::to_string(p[i]);
  }
  return s.empty() ? "Intercept" : s;
}

Eigen::VectorXd term_vector(const Eigen::VectorXd& z, const std::vector<Powers>& terms) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t t = 0; t < terms.size(); ++t) {
    double prod = 1.0;
    for (std::size_t j = 0; j < terms[t].size(); ++j) {
      for (int e = 0; e < terms[t][j]; ++e)
        prod *= z(static_cast<Eigen::Index>(j));
    }
    v(static_cast<Eigen::Index>(t)) = prod;
  }
  return v;
}

Eigen::MatrixXd model_matrix(const Eigen::MatrixXd& z, const std::vector<Powers>& terms) {
  Eigen::MatrixXd x(z.rows(), static_cast<Eigen::Index>(terms.size()));
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    x.row(i) = term_vector(z.row(i).transpose(), terms).transpose();
  }
  return x;
}

namespace {

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i)
    c = c * (n - k + i) / i;
  return c;
}

}  // namespace

Eigen::MatrixXd coded_to_actual(const std::vector<Powers>& terms,
                                const std::vector<Factor>& factors) {
  const auto p = static_cast<Eigen::Index>(terms.size());
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(p, p);
  auto index_of = [&](const Powers& q) {
    const auto it = std::find(terms.begin(), terms.end(), q);
    if (it == terms.end()) throw std::logic_error("coded_to_actual: term set is not hierarchical");
    return static_cast<Eigen::Index>(it - terms.begin());
  };
  // ∏_j ((x_j − c_j)/h_j)^{p_j} = ∏_j Σ_{q_j ≤ p_j} C(p_j, q_j) x_j^{q_j} (−c_j)^{p_j−q_j} /
  // h_j^{p_j}
  for (Eigen::Index col = 0; col < p; ++col) {
    const Powers& pw = terms[static_cast<std::size_t>(col)];
    Powers q(pw.size(), 0);
    // Enumerate every q with 0 ≤ q_j ≤ p_j (an odometer).
    while (true) {
      double w = 1.0;
      for (std::size_t j = 0; j < pw.size(); ++j) {
        const double c = coding_centre(factors[j]);
        const double h = coding_half_range(factors[j]);
        w *= binomial(pw[j], q[j]) * std::pow(-c, pw[j] - q[j]) / std::pow(h, pw[j]);
      }
      t(index_of(q), col) += w;
      std::size_t j = 0;
      while (j < pw.size() && q[j] == pw[j])
        q[j++] = 0;
      if (j == pw.size()) break;
      ++q[j];
    }
  }
  return t;
}

}  // namespace sagmill::rsm
