// Gauss–Legendre nodes and weights on [−1, 1], shared by the models that integrate numerically
// (coupled's albedo table, Poulin–Fournier's arcs) and by the compiler's albedo quadrature.
#pragma once

namespace brdfbake::models {

inline constexpr double kGauss8Nodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                           0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
inline constexpr double kGauss8Weights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                             0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
inline constexpr double kGauss4Nodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
inline constexpr double kGauss4Weights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};

// Gauss–Laguerre, 3 and 6 points: ∫_0^∞ e^{−t} h(t) dt ≈ Σ w_k h(t_k). Stored as w_k e^{t_k},
// the weights of ∫_0^∞ F(t) dt ≈ Σ (w_k e^{t_k}) F(t_k) for an F that decays like e^{−t}.
inline constexpr double kLaguerre3Nodes[3] = {0.4157745567834791, 2.2942803602790423, 6.2899450829374800};
inline constexpr double kLaguerre3ScaledWeights[3] = {1.0776928592709225, 2.7621429619015876, 5.6010946254344370};
inline constexpr double kLaguerre6Nodes[6] = {0.22284660417926069, 1.1889321016726231, 2.9927363260593141,
                                              5.7751435691045101,  9.8374674183825892, 15.982873980601703};
inline constexpr double kLaguerre6ScaledWeights[6] = {0.57353550742273807, 1.3692525907123045, 2.2606845933826722,
                                                      3.3505245823554568,  4.8868268002108248, 7.8490159455958217};

// Gauss–Hermite, 10 points (weight e^{−t²}), the positive half: ∫ F(t) dt ≈ Σ ±(w_k e^{t_k²})
// F(±t_k) for an F that falls like e^{−t²}; stored, like Laguerre's, as w_k e^{t_k²}.
inline constexpr double kHermite10Nodes[5] = {0.3429013272237046, 1.0366108297895136, 1.7566836492998816,
                                              2.5327316742327897, 3.4361591188377380};
inline constexpr double kHermite10ScaledWeights[5] = {0.6870818539512734, 0.7032963231049063, 0.7414419319435656,
                                                      0.8206661264048175, 1.0254516913657360};

}  // namespace brdfbake::models
