/* Rotations: rotation vectors (axis * angle), Z-Y-X angles, and the kinematic map
 * between a rotation vector's rate and the angular velocity. Pure functions. */
#ifndef FSS_MATH_ROTATION_H
#define FSS_MATH_ROTATION_H

#include "math/vec3.h"

/* exp([phi]x): rotation matrix of rotation vector phi (rad). */
m3 rot_exp(v3 phi);
/* log: rotation vector of R (angle in [0, pi]). */
v3 rot_log(m3 R);
/* R = Rz(phi) Ry(theta) Rx(psi): the paper's end-effector angles (App. A, after A.3). */
m3 rot_zyx(double psi, double theta, double phi);
/* Inverse of rot_zyx (angles for |theta| < pi/2); out = {psi, theta, phi}. */
void rot_zyx_angles(m3 R, double out[3]);
/* Angular velocity (in the fixed frame) from Z-Y-X angle rates: w = E(angles) * rates. */
m3 rot_zyx_rate_matrix(double psi, double theta, double phi);
/* Inverse of the left Jacobian of SO(3): with R = exp([phi]x) R0 and w the angular
 * velocity in the fixed frame, d(phi)/dt = rot_left_jacobian_inv(phi) * w. */
m3 rot_left_jacobian_inv(v3 phi);
/* rot_exp(phi) and rot_left_jacobian_inv(phi) together (same results, one sin and cos). */
void rot_exp_jlinv(v3 phi, m3 *R, m3 *Jinv);
/* Left Jacobian itself: w = J_l(phi) d(phi)/dt. */
m3 rot_left_jacobian(v3 phi);
/* Re-orthonormalise a nearly orthonormal matrix (Gram-Schmidt on columns). */
m3 rot_orthonormalize(m3 R);

#endif
