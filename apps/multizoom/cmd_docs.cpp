#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "docs_configuration.hpp"
#include "multizoom/cooling/table.hpp"

namespace multizoom::app {

Action add_docs(CLI::App& app) {
  CLI::App* c = app.add_subcommand("docs", "Print documentation generated from the code");
  c->require_subcommand(1);
  CLI::App* conf = c->add_subcommand(
      "configuration",
      "Print the reference of every `multizoom run` key (Markdown; the generated block of "
      "docs/configuration.md, rewritten by scripts/gen-config-docs)");
  CLI::App* cool = c->add_subcommand(
      "cooling",
      "Print the cooling functions the code uses, Lambda / n_H^2 [erg cm^3 / s] and mu, at log T = "
      "2 to 9 in steps of 0.05 (CSV): kwh96, wss09 primordial and wss09 at solar metallicity");
  auto x = std::make_shared<double>(0.76), zsun = std::make_shared<double>(0.0129);
  cool->add_option("--hydrogen-fraction", *x, "hydrogen mass fraction X")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  cool->add_option("--solar-metallicity", *zsun, "Z_sun of the wss09 metal scaling")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return [conf, cool, x, zsun]() {
    if (conf->parsed()) {
      std::fputs(configuration_reference().c_str(), stdout);
      return 0;
    }
    if (!cool->parsed()) return 2;  // unreachable: CLI11 requires the topic
    const cooling::CoolingTable k(cooling::Model::Kwh96, *x, *zsun);
    const cooling::CoolingTable w(cooling::Model::Wss09, *x, *zsun);
    std::fputs("log_T,T_K,lambda_kwh96,mu_kwh96,lambda_wss09_Z0,lambda_wss09_Zsun,mu_wss09\n",
               stdout);
    for (int i = 0; i <= 140; ++i) {
      const double lt = 2.0 + 0.05 * i, T = std::pow(10.0, lt);
      std::fputs(
          fmt::format("{:.2f},{:.6e},{:.6e},{:.6f},{:.6e},{:.6e},{:.6f}\n", lt, T, k.lambda(T, 0.0),
                      k.mu(T), w.lambda(T, 0.0), w.lambda(T, *zsun), w.mu(T))
              .c_str(),
          stdout);
    }
    return 0;
  };
}

}  // namespace multizoom::app
