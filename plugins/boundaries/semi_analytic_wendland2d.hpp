// Closed-form wall integrals of the 2D Wendland C2 kernel for semi-analytic walls.
#pragma once

namespace flumen::semi_analytic {

// Gamma_as: the kernel mass behind a straight wall segment (the part of the support of
// a particle at normal distance delta > 0 from the segment's line that lies beyond the
// segment), for the 2D Wendland C2 kernel of smoothing length h. The segment spans the
// tangential coordinates t0 < t1, measured from the foot of the perpendicular. The wall
// factor of a particle is gamma_a = 1 - sum_s Gamma_as (Ferrand et al. 2013).
double segment_volume_integral(double delta, double t0, double t1, double h);

// G_as = integral of W over the segment, so that grad gamma_as = G_as n_s with n_s the
// unit normal into the fluid (Ferrand et al. 2013; docs/physics/boundaries.md 5d.1).
double segment_surface_integral(double delta, double t0, double t1, double h);

// First moment along the segment, int_s tau W dS with tau measured from the foot of the
// perpendicular (dimensionless): sigma2 [P(q(t0)) - P(q(t1))], q = sqrt(delta^2 + tau^2)/h,
// since d/dtau P(q) = -(tau/h^2) w(q).
double segment_first_moment(double delta, double t0, double t1, double h);

}  // namespace flumen::semi_analytic
