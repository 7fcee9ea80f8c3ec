// Linear (Airy) wave theory and first-order wavemaker theory: the dispersion relation,
// group velocity, Biesel's transfer functions and Madsen's second-order piston correction
// (docs/physics/waves.md 6.4-6.7).
#pragma once

namespace flumen::waves {

// The wave number k (1/m) of a linear wave of angular frequency omega (rad/s) in water of
// depth d (m) under gravity g (m/s^2): omega^2 = g k tanh(k d), by Newton's method from
// Fenton & McKee's (1990) explicit start (docs/physics/waves.md 6.4).
double wave_number(double omega, double depth, double g);

// Group velocity c_g = (omega / 2k) (1 + 2kd / sinh 2kd) (m/s).
double group_velocity(double omega, double k, double depth);

// Biesel (1951) piston: wave height over full stroke, H/S0 = 4 sinh^2(kd)/(sinh 2kd + 2kd).
double piston_height_to_stroke(double kd);

// Biesel flap hinged at height l above the bed (l/d = hinge_fraction in [0, 1)), S0 the
// stroke at the still-water level:
//   H/S0 = 4 sinh(kd)/(sinh 2kd + 2kd) [sinh kd - (cosh kd - cosh kl)/(k (d - l))]
// (docs/physics/waves.md 6.6; l = 0 gives the bottom-hinged flap).
double flap_height_to_stroke(double kd, double hinge_fraction);

// Madsen (1971): the amplitude (m) of the sin(2 omega t) term added to a piston's motion
// X = (S0/2) sin(omega t) so that no free second harmonic is generated,
//   (H^2 / 32 d) (3 cosh kd / sinh^3 kd - 2 / m1),  m1 = H/S0 of the piston
// (docs/physics/waves.md 6.7).
double madsen_second_order_amplitude(double height, double k, double depth);

}  // namespace flumen::waves
