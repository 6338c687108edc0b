// Kinetic theory of granular flow: coefficients and local-equilibrium temperatures against
// tests/reference/kinetic_theory_reference.py, hand values, limits, and the registry path.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "quicksand/closures/registry.hpp"

using namespace quicksand::closures;
using Catch::Matchers::Contains;

namespace {

const double sqrt_pi = std::sqrt(std::numbers::pi);

// Closed forms in a different arrangement from the script's: rounding only (they agree to 1e-14).
Approx reference(double value) { return Approx(value).epsilon(1e-13); }
// The script finds Theta by bisection on the balance itself (to the last bit of sqrt(Theta)); the
// balance is well conditioned here, so the closed-form root agrees to a few ulps of Theta.
Approx bisected(double value) { return Approx(value).epsilon(1e-13); }

// The script's STATES: eps_s, theta, d, rho_s, e; g0 from Carnahan-Starling of eps_s.
const double g0_k1 = 2.4781341107871726;  // Carnahan-Starling at 0.3 (the script)
const double g0_k2 = 7.956104252400551;   // and at 0.55
const KineticTheoryState k1{0.3, 1e-3, 9e-4, 2650.0, 0.6, g0_k1};
const KineticTheoryState k2{0.55, 1e-4, 9e-4, 2650.0, 0.9, g0_k2};

struct Strain {
  const char* name;
  double tr_D, D_D;
};
const Strain strains[] = {{"expanding", 0.5, 10.0}, {"compressing", -0.5, 10.0}, {"shear", 0.0, 50.0}};

void check_coefficients(const KineticTheoryCoefficients& c, double p_s, double mu_s, double lambda_s, double kappa, double gamma) {
  CHECK(c.p_s == reference(p_s));
  CHECK(c.mu_s == reference(mu_s));
  CHECK(c.lambda_s == reference(lambda_s));
  CHECK(c.kappa == reference(kappa));
  CHECK(c.gamma == reference(gamma));
}

// Production minus dissipation of granular energy at the state's theta.
double balance(const KineticTheoryCoefficients& c, double tr_D, double D_D) {
  return -c.p_s * tr_D + 2.0 * c.mu_s * D_D + c.lambda_s * tr_D * tr_D - c.gamma;
}

}  // namespace

TEST_CASE("Syamlal-Rogers-O'Brien coefficients match the reference script", "[kinetic-theory]") {
  // python3 tests/reference/kinetic_theory_reference.py
  check_coefficients(syamlal_1993_coefficients(k1), 1.89131195335277, 0.01710665766522873, 0.008841573159382268,
                     0.04302213179373034, 89.98227379052487);
  check_coefficients(make_kinetic_theory("syamlal-1993")->coefficients(k2), 2.423568587105625, 0.0630707175152948,
                     0.03999398410131625, 0.20060477361909623, 9.115681012390313);
}

TEST_CASE("Lun et al. coefficients match the reference script", "[kinetic-theory]") {
  // python3 tests/reference/kinetic_theory_reference.py
  check_coefficients(lun_1984_coefficients(k1), 2.68631195335277, 0.020033275752398366, 0.006890494434602514,
                     0.05188654812455929, 89.98227379052484);
  check_coefficients(make_kinetic_theory("lun-1984")->coefficients(k2), 2.569318587105625, 0.0633481445126269,
                     0.03980903276976154, 0.20837699290151415, 9.115681012390324);
}

TEST_CASE("kinetic theory by hand: pressures, dissipation, and the two K3 forms", "[kinetic-theory]") {
  const auto& s = k1;
  const KineticTheoryCoefficients syamlal = syamlal_1993_coefficients(s);
  const KineticTheoryCoefficients lun = lun_1984_coefficients(s);
  // p_s = 2 (1+e) rho_s g0 eps_s^2 Theta: collisional only
  CHECK(syamlal.p_s == Approx(2.0 * 1.6 * 2650.0 * g0_k1 * 0.09 * 1e-3).epsilon(1e-14));
  // Lun et al. add the kinetic part eps_s rho_s Theta.
  CHECK(lun.p_s - syamlal.p_s == Approx(0.3 * 2650.0 * 1e-3).epsilon(1e-13));
  // gamma = 12 (1 - e^2) rho_s g0 eps_s^2 Theta^1.5 / (d sqrt(pi)), the same in both
  const double gamma = 12.0 * (1.0 - 0.36) * 2650.0 * g0_k1 * 0.09 * std::pow(1e-3, 1.5) / (9e-4 * sqrt_pi);
  CHECK(syamlal.gamma == Approx(gamma).epsilon(1e-14));
  CHECK(lun.gamma == Approx(gamma).epsilon(1e-14));
  // lambda_s + 2/3 mu_s is the bulk viscosity 4/3 (1+e) rho_s d eps_s^2 g0 sqrt(Theta/pi) in both
  const double bulk = 4.0 / 3.0 * 1.6 * 2650.0 * 9e-4 * 0.09 * g0_k1 * std::sqrt(1e-3 / std::numbers::pi);
  CHECK(syamlal.lambda_s + 2.0 / 3.0 * syamlal.mu_s == Approx(bulk).epsilon(1e-13));
  CHECK(lun.lambda_s + 2.0 / 3.0 * lun.mu_s == Approx(bulk).epsilon(1e-13));
  // At e = 1/3, MFiX's coded (1+3e)/2 equals the 1993 guide's printed 1:
  // mu_s = (d rho_s/2) {sqrt(pi)/(3 (3-e)) [1 + 0.4 (1+e)(3e-1) eps g0] + 8 eps g0 (1+e)/(5 sqrt(pi))} eps sqrt(Theta)
  KineticTheoryState third = s;
  third.e = 1.0 / 3.0;
  const double eg = 0.3 * g0_k1;
  const double printed = 0.5 * 9e-4 * 2650.0 * (sqrt_pi / (3.0 * (3.0 - third.e)) * 1.0 + 8.0 * eg * (1.0 + third.e) / (5.0 * sqrt_pi)) *
                         0.3 * std::sqrt(1e-3);
  CHECK(syamlal_1993_coefficients(third).mu_s == Approx(printed).epsilon(1e-14));
  // ... and at e = 0.6 they differ by the dilute term's factor 1.4.
  const double printed_06 = 0.5 * 9e-4 * 2650.0 *
                            (sqrt_pi / (3.0 * 2.4) * (1.0 + 0.4 * 1.6 * 0.8 * eg) + 8.0 * eg * 1.6 / (5.0 * sqrt_pi)) * 0.3 *
                            std::sqrt(1e-3);
  const double coded_06 = printed_06 + 0.5 * 9e-4 * 2650.0 * sqrt_pi / (3.0 * 2.4) * 0.4 * 0.3 * std::sqrt(1e-3);
  CHECK(syamlal.mu_s == Approx(coded_06).epsilon(1e-14));
  CHECK(syamlal.mu_s != Approx(printed_06).epsilon(1e-3));
}

TEST_CASE("no solids stress in an empty cell, and the dilute limits", "[kinetic-theory][limits]") {
  KineticTheoryState empty = k1;
  empty.eps_s = 0.0;
  empty.g0 = 1.0;
  for (const auto name : closure_names(Family::kinetic_theory)) {
    INFO(std::string(name));
    const auto law = make_kinetic_theory(name);
    const KineticTheoryCoefficients c = law->coefficients(empty);
    CHECK(c.p_s == 0.0);
    CHECK(c.mu_s == 0.0);
    CHECK(c.lambda_s == 0.0);
    CHECK(c.kappa == 0.0);
    CHECK(c.gamma == 0.0);
    CHECK(law->algebraic_temperature(empty, 0.5, 10.0) == 0.0);
  }
  // Syamlal's coefficients vanish continuously (every one carries eps_s).
  KineticTheoryState dilute = empty;
  dilute.eps_s = 1e-12;
  const KineticTheoryCoefficients s = syamlal_1993_coefficients(dilute);
  CHECK(s.mu_s < 1e-12);
  CHECK(s.kappa < 1e-12);
  // Lun et al.'s kinetic viscosity and conductivity tend to the dilute-gas values instead (the
  // theory's, independent of density), so eps_s = 0 is a step: mu_dil/(eta (2 - eta)), kappa_dil.
  const double eta = 0.8;
  const double mu_dil = 5.0 / 96.0 * 2650.0 * 9e-4 * std::sqrt(std::numbers::pi * 1e-3);
  const double kappa_dil = 75.0 * 2650.0 * 9e-4 * std::sqrt(std::numbers::pi * 1e-3) / (48.0 * eta * (41.0 - 33.0 * eta));
  const KineticTheoryCoefficients l = lun_1984_coefficients(dilute);
  CHECK(l.mu_s == Approx(mu_dil / (eta * (2.0 - eta))).epsilon(1e-10));
  CHECK(l.lambda_s == Approx(-2.0 / 3.0 * mu_dil / (eta * (2.0 - eta))).epsilon(1e-10));
  CHECK(l.kappa == Approx(kappa_dil).epsilon(1e-10));
  CHECK(l.p_s < 1e-8);
  // No granular temperature, no stress.
  KineticTheoryState cold = k1;
  cold.theta = 0.0;
  const KineticTheoryCoefficients c = syamlal_1993_coefficients(cold);
  CHECK(c.p_s == 0.0);
  CHECK(c.mu_s == 0.0);
  CHECK(c.gamma == 0.0);
}

TEST_CASE("algebraic temperature: the script's bisection, the balance, and pure shear by hand", "[kinetic-theory]") {
  // python3 tests/reference/kinetic_theory_reference.py (bisection on the balance, not the quadratic)
  const double syamlal_k1[] = {3.2295549640493914e-06, 4.534477900032782e-06, 1.9011141800053136e-05};
  const double lun_k1[] = {3.5788776604528365e-06, 5.5876547148378415e-06, 2.226358026808151e-05};
  const double syamlal_k2[] = {9.788487016822526e-06, 1.9873729874107466e-05, 6.918925468055229e-05};
  const double lun_k2[] = {9.6337235738485e-06, 2.0368153481116714e-05, 6.949359507701297e-05};
  const auto syamlal = make_kinetic_theory("syamlal-1993");
  const auto lun = make_kinetic_theory("lun-1984");
  for (int i = 0; i < 3; ++i) {
    const Strain& strain = strains[i];
    INFO(strain.name);
    CHECK(syamlal->algebraic_temperature(k1, strain.tr_D, strain.D_D) == bisected(syamlal_k1[i]));
    CHECK(lun->algebraic_temperature(k1, strain.tr_D, strain.D_D) == bisected(lun_k1[i]));
    CHECK(syamlal->algebraic_temperature(k2, strain.tr_D, strain.D_D) == bisected(syamlal_k2[i]));
    CHECK(lun->algebraic_temperature(k2, strain.tr_D, strain.D_D) == bisected(lun_k2[i]));
    // At the returned Theta production equals dissipation.
    for (const auto* law : {syamlal.get(), lun.get()}) {
      KineticTheoryState at = k2;
      at.theta = law->algebraic_temperature(k2, strain.tr_D, strain.D_D);
      const KineticTheoryCoefficients c = law->coefficients(at);
      CHECK(std::abs(balance(c, strain.tr_D, strain.D_D)) < 1e-12 * c.gamma);
    }
  }
  // Pure shear (tr D = 0): Theta = 2 mu_s(1) D:D / gamma(1), the coefficients at Theta = 1.
  KineticTheoryState unit = k1;
  unit.theta = 1.0;
  const KineticTheoryCoefficients c1 = syamlal_1993_coefficients(unit);
  CHECK(syamlal_1993_algebraic_temperature(k1, 0.0, 50.0) == Approx(2.0 * c1.mu_s * 50.0 / c1.gamma).epsilon(1e-14));
  // Compression heats, expansion cools, at the same D:D.
  CHECK(syamlal_1993_algebraic_temperature(k1, -0.5, 10.0) > syamlal_1993_algebraic_temperature(k1, 0.5, 10.0));
  CHECK(syamlal_1993_algebraic_temperature(k1, 0.0, 0.0) == 0.0);
}

TEST_CASE("algebraic temperature refuses states with no finite balance", "[kinetic-theory][limits]") {
  KineticTheoryState elastic = k1;
  elastic.e = 1.0;  // no dissipation
  CHECK_THROWS_AS(syamlal_1993_algebraic_temperature(elastic, 0.0, 10.0), std::domain_error);
  CHECK_THROWS_AS(lun_1984_algebraic_temperature(elastic, -0.5, 10.0), std::domain_error);
  // ... unless the pressure work takes the energy out: b x = c, x = (2 M D:D + L tr(D)^2)/(P tr(D)).
  KineticTheoryState unit = elastic;
  unit.theta = 1.0;
  const KineticTheoryCoefficients c = syamlal_1993_coefficients(unit);
  const double x = (2.0 * c.mu_s * 10.0 + c.lambda_s * 0.25) / (c.p_s * 0.5);
  CHECK(syamlal_1993_algebraic_temperature(elastic, 0.5, 10.0) == Approx(x * x).epsilon(1e-13));
  CHECK(syamlal_1993_algebraic_temperature(elastic, 0.0, 0.0) == 0.0);
  // Nearly elastic grains approach that limit continuously: the root is taken without cancellation
  // (the printed (-b + sqrt(b^2 + 4ac))/(2a) would lose ~1e-5 here, with 4ac/b^2 ~ 1e-11).
  KineticTheoryState nearly = k1;
  nearly.e = 1.0 - 1e-13;
  CHECK(syamlal_1993_algebraic_temperature(nearly, 0.5, 10.0) == Approx(x * x).epsilon(1e-9));
  // D:D below tr(D)^2/3 is no strain rate.
  CHECK_THROWS_AS(syamlal_1993_algebraic_temperature(k1, 3.0, 2.0), std::domain_error);
  // tr(D)^2/3 itself is (pure dilation) and gives a finite temperature.
  CHECK(std::isfinite(syamlal_1993_algebraic_temperature(k1, 3.0, 3.0)));
  KineticTheoryState bad = k1;
  bad.theta = -1e-6;
  CHECK_THROWS_AS(syamlal_1993_coefficients(bad), std::domain_error);
  CHECK_THROWS_AS(lun_1984_coefficients(bad), std::domain_error);
}

TEST_CASE("the granular energy equation's sources vanish at the algebraic balance, and keep their signs", "[kinetic-theory]") {
  // At the local-equilibrium Theta (no drag), explicit_source - implicit_rate Theta is the
  // production minus the dissipation: zero. Compression and expansion move the pressure work
  // between the two parts; both stay non-negative.
  const KineticTheoryState at_unit{0.45, 1.0, 0.5e-3, 2650.0, 0.9, 3.2};
  const KineticTheoryCoefficients unit = syamlal_1993_coefficients(at_unit);
  for (const double tr_D : {-4.0, 0.0, 3.0}) {
    const double D_D = 50.0 + tr_D * tr_D;  // a shear of 10 / s plus the dilatation
    const double theta = syamlal_1993_algebraic_temperature(at_unit, tr_D, D_D);
    const GranularEnergySource s = granular_energy_source(unit, theta, tr_D, D_D, 0.0);
    CAPTURE(tr_D, theta, s.explicit_source, s.implicit_rate);
    CHECK(s.explicit_source >= 0.0);
    CHECK(s.implicit_rate >= 0.0);
    CHECK(s.explicit_source - s.implicit_rate * theta == Approx(0.0).margin(1e-12 * s.explicit_source));
  }
  // The drag's 3 beta Theta is a rate.
  const GranularEnergySource without = granular_energy_source(unit, 1e-3, 0.0, 50.0, 0.0),
                             with = granular_energy_source(unit, 1e-3, 0.0, 50.0, 200.0);
  CHECK(with.implicit_rate - without.implicit_rate == Approx(600.0));
  CHECK(with.explicit_source == without.explicit_source);
}

TEST_CASE("fluid-solid exchange of granular energy is -3 beta Theta", "[kinetic-theory]") {
  CHECK(fluid_solid_granular_exchange(2.0e5, 1e-3) == Approx(-600.0).epsilon(1e-15));
  CHECK(fluid_solid_granular_exchange(2.0e5, 0.0) == 0.0);
  CHECK(fluid_solid_granular_exchange(0.0, 1e-3) == 0.0);
}

TEST_CASE("among several solids a phase dissipates by collisions with every phase's grains", "[kinetic-theory]") {
  // gamma_m = 12 (1 - e^2) rho_m eps_m (sum_l eps_l g0_ll) Theta^1.5 / (d_m sqrt(pi)) (MFiX's
  // multi-type form), by hand for a 0.5 mm sand at eps_m = 0.2 beside a phase at 0.25, g0 of 2.1
  // and 2.6, Theta = 1e-3: 12 * 0.19 * 2650 * 0.2 * (0.2 * 2.1 + 0.25 * 2.6) * 1e-4.5 / (5e-4 *
  // 1.7724539) = 46.137 W/m3.
  const KineticTheoryState own{0.2, 1e-3, 0.5e-3, 2650.0, 0.9, 2.1};
  for (const auto& coefficients : {syamlal_1993_coefficients(own), lun_1984_coefficients(own)}) {
    const double partners = 0.2 * 2.1 + 0.25 * 2.6;
    const double expected = 12.0 * (1.0 - 0.81) * 2650.0 * 0.2 * partners * std::pow(1e-3, 1.5) / (0.5e-3 * std::sqrt(std::numbers::pi));
    CHECK(expected == Approx(46.137).epsilon(1e-5));
    CHECK(mixture_collisional_dissipation(coefficients.gamma, 0.2, 2.1, partners) == Approx(expected).epsilon(1e-12));
    // Alone, the phase dissipates as the single-phase theory has it.
    CHECK(mixture_collisional_dissipation(coefficients.gamma, 0.2, 2.1, 0.2 * 2.1) == Approx(coefficients.gamma).epsilon(1e-15));
  }
  // Partners that do not hold the phase itself are a caller's error.
  CHECK_THROWS_AS(mixture_collisional_dissipation(1.0, 0.2, 2.1, 0.1), std::domain_error);
  CHECK_THROWS_AS(mixture_collisional_dissipation(1.0, 0.0, 2.1, 0.5), std::domain_error);
}

TEST_CASE("kinetic theory through the registry", "[kinetic-theory][registry]") {
  // g0 absent: Carnahan-Starling of eps_s, which is state K1's g0.
  const Outputs out = evaluate(closure(Family::kinetic_theory, "syamlal-1993"),
                               {{"eps_s", {0.3}}, {"theta", {1e-3}}, {"d", {9e-4}}, {"rho_s", {2650.0}}, {"e", {0.6}},
                                {"tr_D", {0.5}}, {"D_D", {10.0}}, {"beta", {1e5}}});
  REQUIRE(out.size() == 8);
  const auto value = [&](const char* name) {
    for (const auto& o : out)
      if (o.name == name) return o.values.at(0);
    FAIL("no output " << name);
    return 0.0;
  };
  // python3 tests/reference/kinetic_theory_reference.py
  CHECK(value("g0") == Approx(g0_k1).epsilon(1e-13));
  CHECK(value("p_s") == reference(1.89131195335277));
  CHECK(value("mu_s") == reference(0.01710665766522873));
  CHECK(value("lambda_s") == reference(0.008841573159382268));
  CHECK(value("kappa") == reference(0.04302213179373034));
  CHECK(value("gamma") == reference(89.98227379052487));
  CHECK(value("theta_algebraic") == bisected(3.2295549640493914e-06));
  CHECK(value("phi_f") == Approx(-300.0).epsilon(1e-15));
  const Outputs lun = evaluate(closure(Family::kinetic_theory, "lun-1984"),
                               {{"eps_s", {0.55}}, {"theta", {1e-4}}, {"d", {9e-4}}, {"rho_s", {2650.0}}, {"e", {0.9}}, {"g0", {g0_k2}}});
  REQUIRE(lun.size() == 6);
  CHECK(lun[1].name == "mu_s");
  CHECK(lun[1].values.at(0) == reference(0.0633481445126269));
  CHECK_THROWS_WITH(make_kinetic_theory("syamlal-1994"), Contains("Did you mean \"syamlal-1993\"?"));
}
