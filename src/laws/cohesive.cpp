#include "cleave/laws/cohesive.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace cleave::laws {

double munjiza::area() {
  static const double value = [] {
    constexpr int n = 4096; // composite Simpson; z is smooth, error far below 1e-12
    double s = z(0.0) + z(1.0);
    for (int i = 1; i < n; ++i)
      s += (i % 2 ? 4.0 : 2.0) * z(static_cast<double>(i) / n);
    return s / (3.0 * n);
  }();
  return value;
}

namespace {

using Out = Built<CohesiveLaw>;

/// Penalty stiffnesses K/T0 (section 1). False when the law cannot be built at all.
bool set_elasticity(const CohesiveParams& p, CohesiveLaw& L, Out& out) {
  if (!p.elastic || p.elastic->kind != ElasticParams::Kind::Traction) {
    out.error(Field::Elasticity, "cohesive elements with a traction-separation response need a "
                                 "traction-separation elasticity (Knn, Kss, Ktt)");
    return false;
  }
  if (!(p.thickness > 0.0)) {
    out.error(Field::Section,
              cat("the constitutive thickness ", fmt_g(p.thickness), " must be positive"));
    return false;
  }
  const auto& v = p.elastic->values;
  const char* names[3] = {"Knn", "Kss", "Ktt"};
  double k[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i <= p.n_shear; ++i) {
    k[i] = i < static_cast<int>(v.size()) ? v[i] : 0.0;
    if (!(k[i] > 0.0))
      out.error(Field::Elasticity, cat(names[i], "=", fmt_g(k[i]), " must be positive"));
  }
  L.kn = k[0] / p.thickness;
  L.ks = k[1] / p.thickness;
  L.kt = k[2] / p.thickness;
  return true;
}

/// Criterion and pure-mode onset separations (section 2).
void set_initiation(const CohesiveParams::Initiation& ini, int n_shear, double t0, CohesiveLaw& L,
                    Out& out) {
  const auto& v = ini.values;
  L.has_damage = true;
  L.criterion = ini.criterion;
  if (ini.criterion == Criterion::MohrCoulomb) {
    L.form = CohesiveLaw::Form::MohrCoulomb;
    L.ft = v[0];
    L.cohesion = v[1];
    const double phi = v[2];
    if (!(L.ft > 0.0) || !(L.cohesion > 0.0) || !(phi >= 0.0 && phi < 90.0))
      out.error(Field::Initiation,
                cat("needs ft > 0, c > 0 and 0 <= phi < 90 degrees (got ft=", fmt_g(L.ft),
                    ", c=", fmt_g(L.cohesion), ", phi=", fmt_g(phi), ")"));
    L.tan_phi = std::tan(phi * std::numbers::pi / 180.0);
    // Pure-mode onset separations, used by the checks of the evolution.
    L.dn0 = L.ft / L.kn;
    L.ds0 = L.cohesion / L.ks;
    L.dt0 = n_shear > 1 ? L.cohesion / L.kt : 1.0;
    return;
  }
  const bool strain = ini.criterion == Criterion::MAXE || ini.criterion == Criterion::QUADE;
  L.form = (ini.criterion == Criterion::MAXS || ini.criterion == Criterion::MAXE)
               ? CohesiveLaw::Form::Max
               : CohesiveLaw::Form::Quad;
  const char* names[3] = {strain ? "en0" : "tn0", strain ? "es0" : "ts0", strain ? "et0" : "tt0"};
  const double k[3] = {L.kn, L.ks, L.kt};
  double d0[3] = {1.0, 1.0, 1.0}; // unused shear of 2-D: any positive value
  for (int i = 0; i <= n_shear; ++i) {
    if (!(v[i] > 0.0)) {
      out.error(Field::Initiation, cat(names[i], "=", fmt_g(v[i]), " must be positive"));
      d0[i] = std::numeric_limits<double>::quiet_NaN(); // no onset: no energy check of this mode
      continue;
    }
    d0[i] = strain ? v[i] * t0 : v[i] / k[i];
  }
  L.dn0 = d0[0];
  L.ds0 = d0[1];
  L.dt0 = d0[2];
}

/// Fracture energies per mode (sections 3, 4) and the snap-back check against the elastic
/// energy at initiation.
void set_energies(const CohesiveParams::Evolution& ev, int n_shear, CohesiveLaw& L, Out& out) {
  if (ev.softening == Softening::Tabular)
    out.error(Field::Evolution, "tabular softening needs a separation-based evolution (Abaqus "
                                "defines tabular damage against the separation)");
  if (ev.mixed_mode == MixedMode::ModeIndependent) {
    L.gn = L.gs = L.gt = ev.gc[0];
  } else {
    L.gn = ev.gc[0];
    L.gs = ev.gc[1];
    L.gt = n_shear > 1 ? ev.gc[2] : L.gs;
    if (!(L.power > 0.0))
      out.error(Field::Evolution,
                cat("the mode-mix exponent ", fmt_g(L.power), " must be positive"));
    if (ev.mixed_mode == MixedMode::BK && n_shear > 1 && L.gt != L.gs)
      out.warning(Field::Evolution, cat("the BK law uses GsC=", fmt_g(L.gs),
                                        " for both shears; GtC=", fmt_g(L.gt), " is ignored"));
  }
  // Elastic energy at onset per pure mode, 1/2 k d0^2 = t0^2/(2K).
  const double g0[3] = {0.5 * L.kn * L.dn0 * L.dn0, 0.5 * L.ks * L.ds0 * L.ds0,
                        0.5 * L.kt * L.dt0 * L.dt0};
  const double gc[3] = {L.gn, L.gs, L.gt};
  const char* mode[3] = {"I", "II", "III"};
  for (int i = 0; i <= n_shear; ++i) {
    if (!(gc[i] > 0.0)) {
      out.error(Field::Evolution, cat("Gc=", fmt_g(gc[i]), " must be positive"));
      break;
    }
    // Munjiza's G is the area under the softening branch alone: no lower bound. A mode whose
    // stiffness or onset was refused (g0 not finite) has been reported already.
    if (ev.softening != Softening::Munjiza && std::isfinite(g0[i]) && !(gc[i] > g0[i]))
      out.error(Field::Evolution,
                cat("Gc=", fmt_g(gc[i]), " is below the elastic energy t0^2/(2K)=", fmt_g(g0[i]),
                    " at initiation (mode ", mode[i], ")"));
  }
}

/// Tabular damage against the separation after onset (section 4): the table starts at u = 0.
void set_table(const CohesiveParams::Evolution& ev, CohesiveLaw& L, Out& out) {
  double last_u = -1.0, last_d = 0.0;
  for (std::size_t r = 0; r < ev.table.size(); ++r) {
    const double d = ev.table[r][0], u = ev.table[r][1];
    if (!(u > last_u) || !(d >= last_d) || d > 1.0) {
      out.error(Field::Evolution,
                cat("row ", r + 1, " (D=", fmt_g(d), ", u=", fmt_g(u),
                    "): u must increase and D must not decrease and stay in [0, 1]"));
      break;
    }
    if (r == 0 && u > 0.0) { // start the table at the onset
      L.tab_u.push_back(0.0);
      L.tab_d.push_back(0.0);
    }
    L.tab_u.push_back(u);
    L.tab_d.push_back(d);
    last_u = u;
    last_d = d;
  }
  if (L.tab_u.size() < 2) {
    L.tab_u = {0.0, 1.0};
    L.tab_d = {0.0, 0.0};
  }
}

/// Softening against the separation after onset (section 4): linear, exponential, tabular.
void set_separations(const CohesiveParams::Evolution& ev, CohesiveLaw& L, Out& out) {
  if (ev.mixed_mode != MixedMode::ModeIndependent)
    out.error(Field::Evolution,
              "BK and power-law mode mixing need an energy-based damage evolution");
  if (ev.softening == Softening::Tabular) {
    set_table(ev, L, out);
    return;
  }
  L.u_f = ev.u_f;
  if (!(L.u_f > 0.0))
    out.error(Field::Evolution, cat("delta_f - delta_0=", fmt_g(L.u_f), " must be positive"));
  if (ev.softening == Softening::Exponential) {
    L.alpha = ev.alpha;
    if (!(L.alpha > 0.0))
      out.error(Field::Evolution, cat("alpha=", fmt_g(L.alpha), " must be positive"));
  }
}

/// Damage evolution (sections 3, 4); needs an initiation.
void set_evolution(const CohesiveParams::Evolution& ev, int n_shear, CohesiveLaw& L, Out& out) {
  L.has_evolution = true;
  L.energy = ev.energy;
  L.softening = ev.softening;
  L.mixed_mode = ev.mixed_mode;
  L.power = ev.power;
  if (L.energy)
    set_energies(ev, n_shear, L, out);
  else
    set_separations(ev, L, out);
}

/// Damage cap and viscous regularisation (sections 6, 7).
void set_controls(const CohesiveParams& p, CohesiveLaw& L, Out& out) {
  if (!(p.max_degradation > 0.0 && p.max_degradation <= 1.0))
    out.error(Field::Controls,
              cat("the maximum degradation ", fmt_g(p.max_degradation), " must lie in (0, 1]"));
  L.max_degradation = p.max_degradation;
  L.viscosity = p.viscosity ? *p.viscosity : p.stabilization.value_or(0.0);
  if (!(L.viscosity >= 0.0))
    out.error(p.viscosity ? Field::Controls : Field::Stabilization,
              cat("the viscosity ", fmt_g(L.viscosity), " must not be negative"));
}

} // namespace

Built<CohesiveLaw> make_cohesive_law(const CohesiveParams& p) {
  CLEAVE_ASSERT(p.n_shear == 1 || p.n_shear == 2, "n_shear = ", p.n_shear);
  Out out;
  CohesiveLaw L;
  L.n_shear = p.n_shear;
  L.thickness = p.thickness;
  L.z_area = munjiza::area();
  if (!set_elasticity(p, L, out)) return out;
  if (p.evolution && !p.initiation)
    out.error(Field::Evolution, "a damage evolution needs a damage initiation");
  if (p.initiation) set_initiation(*p.initiation, p.n_shear, p.thickness, L, out);
  if (p.evolution && p.initiation) set_evolution(*p.evolution, p.n_shear, L, out);
  set_controls(p, L, out);
  if (!out.has_errors()) out.law = std::move(L);
  return out;
}

} // namespace cleave::laws
