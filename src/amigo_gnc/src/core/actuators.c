/* Actuator bridge core: chip levels, valves, propellant, wheel, watchdog; see actuators.h. */
#include "amigo_gnc/actuators.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/asmc.h"

amigo_actuators_params amigo_actuators_params_default(void)
{
    amigo_actuators_params p;
    memset(&p, 0, sizeof p);
    p.thrust_n = 30e-6;               /* paper text (NOTES.md: [14] says milli-newton; kept a parameter) */
    p.r_inner_m = 0.015;              /* assumed, fits the 10 cm chip */
    p.r_outer_m = 0.035;
    /* the nozzle exits on the chip's outer face, relative to the CoM, of the URDF robot through robot.c's
       documented copy (test_urdf_model.c fails when it drifts from urdf/amigo.urdf; -0.08863 m); the
       mission runner sets it from the URDF itself. No effect on torques: thrust is along z. */
    p.chip_z_B_m = amigo_robot_params_default().r_nozzle_B_m[0][2];
    p.isp_s = 60.0;                   /* assumed, sublimate cold gas 50-70 s */
    p.g0_mps2 = 9.80665;
    p.propellant_kg = 0.010;          /* assumed 10 g load */
    p.valve_period_s = 0.5;           /* = control period of config/asmc.yaml */
    p.min_on_time_s = 0.02;           /* assumed MEMS valve */
    p.watchdog_timeout_s = 2.0;       /* four missed control periods */
    p.wheel_J_kgm2 = 2.25e-5;         /* paper */
    p.wheel_max_speed_radps = 5000.0 * 2.0 * AMIGO_PI / 60.0;
    p.wheel_max_torque_nm = 1.0e-4;   /* assumed (small COTS wheels: 0.1-1 mN m) */
    p.cmd_tolerance_rel = 1e-6;
    return p;
}

static int pos_finite(double x) { return isfinite(x) && x > 0.0; }

amigo_status amigo_actuators_params_validate(const amigo_actuators_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos_finite(p->thrust_n) || !pos_finite(p->r_inner_m) || !isfinite(p->r_outer_m) ||
        !(p->r_outer_m > p->r_inner_m) || p->r_outer_m > 0.05 || !isfinite(p->chip_z_B_m))
        return AMIGO_ERR_PARAM;
    if (!pos_finite(p->isp_s) || !pos_finite(p->g0_mps2) || !isfinite(p->propellant_kg) || p->propellant_kg < 0.0)
        return AMIGO_ERR_PARAM;
    if (!pos_finite(p->valve_period_s) || !isfinite(p->min_on_time_s) || p->min_on_time_s < 0.0 ||
        !pos_finite(p->watchdog_timeout_s))
        return AMIGO_ERR_PARAM;
    if (!pos_finite(p->wheel_J_kgm2) || !pos_finite(p->wheel_max_speed_radps) || !pos_finite(p->wheel_max_torque_nm))
        return AMIGO_ERR_PARAM;
    if (!isfinite(p->cmd_tolerance_rel) || p->cmd_tolerance_rel < 0.0 || p->cmd_tolerance_rel > 0.1)
        return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_actuators_torque_levels(const amigo_actuators_params *p, double levels_nm[3])
{
    if (p == NULL || levels_nm == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_actuators_params_validate(p);
    if (st != AMIGO_OK) return st;
    levels_nm[0] = p->thrust_n * p->r_inner_m;
    levels_nm[1] = p->thrust_n * p->r_outer_m;
    levels_nm[2] = p->thrust_n * (p->r_inner_m + p->r_outer_m);
    return AMIGO_OK;
}

static const char *const k_names[AMIGO_ACTUATORS_N_NOZZLES] = {"px_inner", "px_outer", "mx_inner", "mx_outer",
                                                               "py_inner", "py_outer", "my_inner", "my_outer"};

const char *amigo_actuators_nozzle_name(unsigned i) { return i < AMIGO_ACTUATORS_N_NOZZLES ? k_names[i] : "?"; }

amigo_status amigo_actuators_nozzle_position(const amigo_actuators_params *p, unsigned i, double r_B_m[3])
{
    if (p == NULL || r_B_m == NULL) return AMIGO_ERR_NULL;
    if (i >= AMIGO_ACTUATORS_N_NOZZLES) return AMIGO_ERR_RANGE;
    double r = (i % 2 == 0) ? p->r_inner_m : p->r_outer_m;
    switch (i / 2) {
    case 0: amigo_v3_set(r_B_m, 0.0, r, p->chip_z_B_m); break;  /* +x torque */
    case 1: amigo_v3_set(r_B_m, 0.0, -r, p->chip_z_B_m); break; /* -x torque */
    case 2: amigo_v3_set(r_B_m, -r, 0.0, p->chip_z_B_m); break; /* +y torque */
    default: amigo_v3_set(r_B_m, r, 0.0, p->chip_z_B_m); break; /* -y torque */
    }
    return AMIGO_OK;
}

amigo_status amigo_actuators_init(const amigo_actuators_params *p, amigo_actuators_state *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_actuators_params_validate(p);
    if (st != AMIGO_OK) return st;
    memset(s, 0, sizeof *s);
    s->propellant_kg = p->propellant_kg;
    s->watchdog_active = 1;
    s->cmd.mode = AMIGO_ACTUATORS_MODE_OFF;
    return AMIGO_OK;
}

amigo_status amigo_actuators_reset(const amigo_actuators_params *p, amigo_actuators_state *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    s->have_cmd = 0;
    memset(&s->cmd, 0, sizeof s->cmd);
    s->cmd.mode = AMIGO_ACTUATORS_MODE_OFF;
    memset(s->open_s, 0, sizeof s->open_s);
    s->watchdog_active = 1;
    return AMIGO_OK;
}

amigo_status amigo_actuators_set_stuck_closed(const amigo_actuators_params *p, amigo_actuators_state *s,
                                              unsigned i, int stuck)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    if (i >= AMIGO_ACTUATORS_N_NOZZLES) return AMIGO_ERR_RANGE;
    if (stuck) s->stuck_closed_mask |= (1u << i);
    else s->stuck_closed_mask &= ~(1u << i);
    return AMIGO_OK;
}

amigo_status amigo_actuators_submit(const amigo_actuators_params *p, amigo_actuators_state *s,
                                     const amigo_actuators_command *cmd)
{
    if (p == NULL || s == NULL || cmd == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(cmd->t_s) || !amigo_v3_isfinite(cmd->u_B_nm)) {
        s->n_refused_nonfinite++;
        return AMIGO_ERR_NONFINITE;
    }
    double lv[3];
    if (amigo_actuators_torque_levels(p, lv) != AMIGO_OK) return AMIGO_ERR_PARAM;
    double tol = 1.0 + p->cmd_tolerance_rel;
    if ((cmd->mode != AMIGO_ACTUATORS_MODE_OFF && cmd->mode != AMIGO_ACTUATORS_MODE_ATTITUDE &&
         cmd->mode != AMIGO_ACTUATORS_MODE_HOP_BURN && cmd->mode != AMIGO_ACTUATORS_MODE_LIFT) ||
        fabs(cmd->u_B_nm[0]) > lv[2] * tol || fabs(cmd->u_B_nm[1]) > lv[2] * tol ||
        fabs(cmd->u_B_nm[2]) > p->wheel_max_torque_nm * tol) {
        s->n_refused_range++;
        return AMIGO_ERR_RANGE;
    }
    /* quantise x, y to the chip's levels (eq 8); a level within the tolerance snaps to it */
    amigo_actuators_command c = *cmd;
    int quantised = 0;
    for (int i = 0; i < 2; ++i) {
        double a = fabs(c.u_B_nm[i]), q = 0.0;
        for (int k = 2; k >= 0; --k)
            if (a >= lv[k] * (1.0 - p->cmd_tolerance_rel)) { q = lv[k]; break; }
        if (fabs(a - q) > p->cmd_tolerance_rel * lv[2]) quantised = 1;
        c.u_B_nm[i] = c.u_B_nm[i] < 0.0 ? -q : q;
    }
    s->cmd = c;
    s->have_cmd = 1;
    s->n_accepted++;
    if (quantised) s->n_quantised++;
    return quantised ? AMIGO_INFO_CLAMPED : AMIGO_OK;
}

/* nozzles to open for a signed level on axis 0 (x) or 1 (y) */
static void open_for_level(int axis, int level, int open[AMIGO_ACTUATORS_N_NOZZLES])
{
    if (level == 0) return;
    int base = axis * 4 + (level < 0 ? 2 : 0);
    int m = level < 0 ? -level : level;
    if (m == 1 || m == 3) open[base] = 1;     /* inner */
    if (m == 2 || m == 3) open[base + 1] = 1; /* outer */
}

amigo_status amigo_actuators_step(const amigo_actuators_params *p, amigo_actuators_state *s,
                                  const amigo_actuators_input *in, amigo_actuators_output *out)
{
    if (p == NULL || s == NULL || in == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(in->t_s) || !isfinite(in->wheel_speed_radps)) return AMIGO_ERR_NONFINITE;
    double lv[3];
    if (amigo_actuators_torque_levels(p, lv) != AMIGO_OK) return AMIGO_ERR_PARAM;
    const double dt = p->valve_period_s;
    amigo_actuators_output o;
    memset(&o, 0, sizeof o);

    /* watchdog */
    int off = !s->have_cmd || (in->t_s - s->cmd.t_s) > p->watchdog_timeout_s;
    if (off && !s->watchdog_active && s->have_cmd) s->n_watchdog_trips++;
    s->watchdog_active = off;
    o.watchdog_off = off;
    amigo_actuators_mode mode = off ? AMIGO_ACTUATORS_MODE_OFF : s->cmd.mode;

    /* valve commands */
    int want[AMIGO_ACTUATORS_N_NOZZLES] = {0};
    if (mode == AMIGO_ACTUATORS_MODE_HOP_BURN) {
        for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) want[i] = 1;
    } else if (mode == AMIGO_ACTUATORS_MODE_ATTITUDE || mode == AMIGO_ACTUATORS_MODE_LIFT) {
        for (int ax = 0; ax < 2; ++ax) {
            int lev;
            (void)amigo_asmc_sat_levels(lv, s->cmd.u_B_nm[ax] * (1.0 + p->cmd_tolerance_rel), &lev);
            o.level_xy[ax] = lev;
            if (lev == 0 && mode == AMIGO_ACTUATORS_MODE_LIFT)
                for (int k = 0; k < 4; ++k) want[4 * ax + k] = 1; /* balanced pair: lift, no torque */
            else
                open_for_level(ax, lev, want);
        }
    }

    /* on-times with the minimum on-time latch (the watchdog closes at once) */
    double on[AMIGO_ACTUATORS_N_NOZZLES], open_next[AMIGO_ACTUATORS_N_NOZZLES];
    for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        o.valve_cmd[i] = want[i];
        double t_open = s->open_s[i];
        if (want[i]) {
            on[i] = dt;
            open_next[i] = t_open + dt;
        } else if (!off && t_open > 0.0 && t_open < p->min_on_time_s) {
            double rem = p->min_on_time_s - t_open;
            on[i] = rem < dt ? rem : dt;
            open_next[i] = rem <= dt ? 0.0 : t_open + dt;
            o.valve_cmd[i] = 1;
        } else {
            on[i] = 0.0;
            open_next[i] = 0.0;
        }
        if (s->stuck_closed_mask & (1u << i)) on[i] = 0.0;
    }

    /* propellant: m = F t / (Isp g0) per nozzle; an emptying tank scales every on-time down */
    double mdot = p->thrust_n / (p->isp_s * p->g0_mps2);
    double need = 0.0;
    for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) need += mdot * on[i];
    double scale = 1.0;
    if (need > s->propellant_kg) {
        scale = need > 0.0 ? s->propellant_kg / need : 0.0;
        o.propellant_empty = 1;
    }
    double used = 0.0;
    for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        on[i] *= scale;
        used += mdot * on[i];
        o.on_time_s[i] = on[i];
        o.thrust_n[i] = p->thrust_n * on[i] / dt;
        double r[3], f[3] = {0.0, 0.0, o.thrust_n[i]}, tq[3];
        amigo_actuators_nozzle_position(p, (unsigned)i, r);
        amigo_v3_cross(tq, r, f);
        amigo_v3_add(o.torque_B_nm, o.torque_B_nm, tq);
        o.force_B_n[2] += o.thrust_n[i];
    }
    o.propellant_used_kg = used;

    /* wheel: body torque u_z -> motor torque -u_z, torque and speed limits */
    double W = in->wheel_speed_radps;
    double tau_m = (mode == AMIGO_ACTUATORS_MODE_OFF) ? 0.0 : -s->cmd.u_B_nm[2];
    double tau_req = tau_m;
    if (tau_m > p->wheel_max_torque_nm) tau_m = p->wheel_max_torque_nm;
    if (tau_m < -p->wheel_max_torque_nm) tau_m = -p->wheel_max_torque_nm;
    double Wn = W + tau_m * dt / p->wheel_J_kgm2;
    if (Wn > p->wheel_max_speed_radps || Wn < -p->wheel_max_speed_radps) {
        double lim = Wn > 0.0 ? p->wheel_max_speed_radps : -p->wheel_max_speed_radps;
        tau_m = (lim - W) * p->wheel_J_kgm2 / dt;
        if (tau_m > p->wheel_max_torque_nm) tau_m = p->wheel_max_torque_nm;
        if (tau_m < -p->wheel_max_torque_nm) tau_m = -p->wheel_max_torque_nm;
        Wn = W + tau_m * dt / p->wheel_J_kgm2;
    }
    o.wheel_limited = fabs(tau_m - tau_req) > 1e-9 * p->wheel_max_torque_nm;
    o.wheel_torque_nm = tau_m;
    o.wheel_speed_cmd_radps = Wn;

    /* commit */
    for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        s->open_s[i] = open_next[i];
        s->total_on_s[i] += on[i];
    }
    s->propellant_kg -= used;
    if (s->propellant_kg < 0.0 || o.propellant_empty) s->propellant_kg = 0.0; /* emptied: exactly 0 */
    s->propellant_used_kg += used;
    s->n_steps++;
    *out = o;
    return (o.wheel_limited || o.propellant_empty) ? AMIGO_INFO_SATURATED : AMIGO_OK;
}
