#ifndef RLFJ_CORE_BLOCK_NAMES_H_
#define RLFJ_CORE_BLOCK_NAMES_H_

// The names of the generated controllers' blocks (states, gains and
// intermediates), in the paper's notation. The generator names its blocks with
// these constants and the runtime, verify and identify look blocks up with
// them, so a renamed block is one edit here and fails to compile elsewhere
// rather than failing at run time. They are also the keys of meta.json, of
// scenario gain blocks and of log columns, so renaming one changes a file
// format.
namespace rlfj::block {

// ---- link side (Section 3.2), shared by the PSFB and the OFB
inline constexpr const char* p = "p";                    // tanh-filter state (34)
inline constexpr const char* w = "w";                    // integration-by-parts state of Φ̂_v
inline constexpr const char* k = "k";                    // gains (22), (28)
inline constexpr const char* Psi = "Psi";                // (28)
inline constexpr const char* alpha1 = "alpha1";          // (21)
inline constexpr const char* alpha2 = "alpha2";          // (21)
inline constexpr const char* alpha3 = "alpha3";          // (22)
inline constexpr const char* Gamma = "Gamma";            // (30)
inline constexpr const char* Phi_v_hat0 = "Phi_v_hat0";  // Φ̂_v(0)
inline constexpr const char* e = "e";                    // q_d − q (14)
inline constexpr const char* y = "y";                    // Tanh(e_f) (33)
inline constexpr const char* Y_dx = "Y_dx";              // (16)
inline constexpr const char* Y_dx_dot = "Y_dx_dot";
inline constexpr const char* Y_dx_ddot = "Y_dx_ddot";
inline constexpr const char* Phi_v_hat = "Phi_v_hat";    // (30)
inline constexpr const char* q_md = "q_md";              // (28)
inline constexpr const char* eta_L = "eta_L";            // (23); the OFB's uses x̂1 for q_m
inline constexpr const char* u = "u";                    // the control torque

// ---- PSFB (Sections 3–4)
inline constexpr const char* eps_01 = "eps_01";  // filters (43)
inline constexpr const char* eps_02 = "eps_02";
inline constexpr const char* eps_11 = "eps_11";
inline constexpr const char* eps_12 = "eps_12";
inline constexpr const char* eps_21 = "eps_21";
inline constexpr const char* eps_22 = "eps_22";
inline constexpr const char* v_01 = "v_01";
inline constexpr const char* v_02 = "v_02";
inline constexpr const char* theta_L_hat = "theta_L_hat";  // (61)
inline constexpr const char* theta_f_hat = "theta_f_hat";  // (73)
inline constexpr const char* k_L = "k_L";                  // (60)
inline constexpr const char* k_m = "k_m";                  // (72)
inline constexpr const char* k_f1 = "k_f1";                // (42)
inline constexpr const char* k_f2 = "k_f2";
inline constexpr const char* k_n2 = "k_n2";  // nonlinear damping (60)
inline constexpr const char* k_n3 = "k_n3";
inline constexpr const char* k_n4 = "k_n4";
inline constexpr const char* k_n5 = "k_n5";  // nonlinear damping (72)
inline constexpr const char* k_n6 = "k_n6";
inline constexpr const char* J_bar = "J_bar";      // Assumption 2
inline constexpr const char* K_m_bar = "K_m_bar";  // Assumption 2
inline constexpr const char* Gamma_L = "Gamma_L";  // (61)
inline constexpr const char* Gamma_f = "Gamma_f";  // (73)
inline constexpr const char* theta_L_hat0 = "theta_L_hat0";
inline constexpr const char* theta_f_hat0 = "theta_f_hat0";
inline constexpr const char* a = "a";              // q̇_md = a + Ω1 η
inline constexpr const char* Omega_1 = "Omega_1";  // PSFB (58); OFB (92): drift of q̇_md
inline constexpr const char* Omega_2 = "Omega_2";  // PSFB (70); OFB (92)
inline constexpr const char* Omega_3 = "Omega_3";  // PSFB (70); OFB (93)
inline constexpr const char* Omega_4 = "Omega_4";  // PSFB (70); OFB (93)
inline constexpr const char* Y_L = "Y_L";          // (56)
inline constexpr const char* u_m = "u_m";          // (60)
inline constexpr const char* eta_m = "eta_m";      // (59)
inline constexpr const char* Y_f = "Y_f";          // (70)

// ---- OFB (Section 5, docs/ofb.md)
inline constexpr const char* rho = "rho";        // observer state ϱ (86)
inline constexpr const char* x2_hat = "x2_hat";  // observer estimate x̂2 (87)
inline constexpr const char* k_s = "k_s";        // (89), (91)
inline constexpr const char* k_n7 = "k_n7";      // (91)
inline constexpr const char* k_n8 = "k_n8";      // (89)
inline constexpr const char* k_o = "k_o";        // observer gain of (86), (88); the paper's K_m
inline constexpr const char* J = "J";            // known actuator parameters
inline constexpr const char* B = "B";
inline constexpr const char* K_m = "K_m";
inline constexpr const char* x1_hat = "x1_hat";  // (88)
inline constexpr const char* x_2d = "x_2d";      // (91)
inline constexpr const char* eta_a = "eta_a";    // (90)

}  // namespace rlfj::block

#endif  // RLFJ_CORE_BLOCK_NAMES_H_
