/*
 * hydrajax_ctrl.h -- force controller of the deep-sea hydraulic joint, exported by
 * `hydrajax export` (docs/deployment.md).  C99, no heap, no recursion, <math.h> only.
 *
 * Units: SI everywhere (m, Pa, N, s) except the valve command, in mA.
 *
 * Use, once per sample t_k (period HJ_TS_S of hydrajax_ctrl_constants.h):
 *
 *     hj_state s;  hj_meas m;  hj_diag d;
 *     hj_init(&s, depth_m, &m0);                  // m0: the readings at the first sample
 *     for (;;) {
 *         read_sensors(&m);                       // x_p, P_1s, P_2s at t_k
 *         u_ma = hj_step(&s, &m, f_ref_n, f_ref_rate_n_per_s, &d);
 *         apply_valve_current(u_ma);              // held until t_k+1
 *     }
 *
 * The first hj_step is given the same readings as hj_init (the sample t_0).
 */
#ifndef HYDRAJAX_CTRL_H
#define HYDRAJAX_CTRL_H

#include "hydrajax_ctrl_constants.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One sample of the sensors. */
typedef struct {
    double x_p_m;  /* piston displacement, m (0 at the rest position of the model) */
    double p1s_pa; /* pressure at valve port A, Pa (gauge to the compensated ambient) */
    double p2s_pa; /* pressure at valve port B, Pa (gauge to the compensated ambient) */
} hj_meas;

/* hj_diag.flags bits. */
#define HJ_FLAG_SATURATED 0x01u    /* the raw command was beyond +-HJ_U_MAX_MA and was clipped */
#define HJ_FLAG_HELD 0x02u         /* a reading was replaced by the last good one */
#define HJ_FLAG_NONFINITE 0x04u    /* ... because it was NaN or +-inf */
#define HJ_FLAG_OUT_OF_RANGE 0x08u /* ... because it was outside the plausibility window */
#define HJ_FLAG_REF_HELD 0x10u     /* a non-finite reference (or rate) was replaced by the last good one */
#define HJ_FLAG_NOT_READY 0x20u    /* no complete good measurement yet: command 0 mA */
#define HJ_FLAG_COMMAND_ZEROED 0x40u /* the command came out non-finite: 0 mA was returned */

/* Per-sample internals (what hydrajax's Trajectory records of the controller). */
typedef struct {
    double force_pipeline_n;   /* estimated piston force fed back, N (pipeline model + DC anchor) */
    double force_valve_port_n; /* A1 P_1s - A2 P_2s of the (pre-filtered) readings, N */
    double p1c_hat_pa;         /* estimated chamber pressures, Pa */
    double p2c_hat_pa;
    double v_hat_m_per_s;      /* ESO piston velocity, m/s */
    double d_hat_m_per_s2;     /* ESO disturbance, m/s^2 */
    double u_raw_ma;           /* command before saturation, mA */
    double k1f_per_s;          /* gains in use (scheduled for EFABC), 1/s */
    double k2f_per_s;
    double theta4_hat;         /* adaptive estimates (EABC, EFABC) */
    double theta5_hat;
    unsigned int flags;        /* HJ_FLAG_* */
} hj_diag;

/* Controller memory: everything a sample needs from the one before. */
typedef struct {
    double z[HJ_NZ];              /* front end: ESO (3) + two estimator lines */
    double w_prev[3];             /* the previous (pre-filtered) readings */
    double phi[HJ_NZ][HJ_NZ];     /* front-end matrices at the working depth */
    double gamma_prev[HJ_NZ][3];
    double gamma_now[HJ_NZ][3];
    double line_resistance_pa_s_per_m3; /* DC resistance of one line at the working depth */
    double depth_m;               /* working depth the matrices are for, m */
    double pi_integral_n_s;
    double theta4_hat, theta5_hat, x4f_m, x4_hat_m;
    double e3_prev_pa;
    double anchor_n;
    double line_drop_n;
    double edge_ref_prev_n, edge_rate_prev_n_per_s, edge_residue_n; /* reference edge shaping */
    hj_meas last_good;            /* the last readings that passed the checks */
    hj_meas prefiltered;
    double f_ref_last_n, f_ref_rate_last_n_per_s;
    int first_sample;
    int ready;
} hj_state;

/* Return codes of hj_init / hj_set_depth. */
#define HJ_OK 0
#define HJ_DEPTH_CLAMPED 1   /* depth outside the exported table: its nearest end is used */
#define HJ_ERR_DEPTH (-1)    /* depth not finite: the table's first depth (init) or the old one */
#define HJ_ERR_MEAS (-2)     /* m0 incomplete: 0 mA until a complete good measurement arrives */

int hj_init(hj_state *s, double depth_m, const hj_meas *m0);
double hj_step(hj_state *s, const hj_meas *m, double f_ref_n, double f_ref_rate_n_per_s,
               hj_diag *d);
int hj_set_depth(hj_state *s, double depth_m);
unsigned long hj_state_size(void);

#ifdef __cplusplus
}
#endif

#endif /* HYDRAJAX_CTRL_H */
