/* Per-robot hop sequencer state machine; see sequencer.h. */
#include "amigo_gnc/sequencer.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_seq_params amigo_seq_params_default(void)
{
    amigo_seq_params p;
    p.plan_timeout_s = 60.0;
    p.orient_tol_rad = 0.05;
    p.orient_rate_tol_radps = 5e-4;
    p.orient_hold_s = 10.0;
    p.orient_timeout_s = 3000.0;   /* a full detumble at 30 uN is ~1500 s (attsim) */
    p.burn_timeout_s = 900.0;      /* 5 cm/s at 2.3e-4 m/s^2 is ~220 s (NOTES.md) */
    p.coast_timeout_s = 20000.0;
    p.rest_speed_mps = 1e-3;
    p.rest_rate_radps = 1e-3;
    p.settle_hold_s = 30.0;
    p.tilt_max_rad = 0.35;
    p.tilt_ok_rad = 0.1;
    p.upright_timeout_s = 600.0;
    p.upright_max_attempts = 3;
    p.upright_airborne_max_s = 3600.0;
    p.science_dwell_s = 600.0;
    p.propellant_reserve_kg = 5e-4;
    p.liftoff_burn_s = 0.0;        /* off: the original machine (the batch runner has its own lift-off) */
    p.quiet_after_touchdown = 0;
    p.coast_hold_launch = 0;
    return p;
}

static int pos(double x) { return isfinite(x) && x > 0.0; }
static int nonneg(double x) { return isfinite(x) && x >= 0.0; }

amigo_status amigo_seq_params_validate(const amigo_seq_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos(p->plan_timeout_s) || !pos(p->orient_tol_rad) || !pos(p->orient_rate_tol_radps) ||
        !nonneg(p->orient_hold_s) || !pos(p->orient_timeout_s) || !pos(p->burn_timeout_s) ||
        !pos(p->coast_timeout_s) || !pos(p->rest_speed_mps) || !pos(p->rest_rate_radps) ||
        !nonneg(p->settle_hold_s) || !pos(p->tilt_max_rad) || p->tilt_max_rad > AMIGO_PI ||
        !pos(p->tilt_ok_rad) || p->tilt_ok_rad > p->tilt_max_rad || !pos(p->upright_timeout_s) ||
        !pos(p->upright_airborne_max_s) ||
        p->upright_max_attempts < 1 || !nonneg(p->science_dwell_s) || !nonneg(p->propellant_reserve_kg) ||
        !nonneg(p->liftoff_burn_s) || (p->quiet_after_touchdown != 0 && p->quiet_after_touchdown != 1) ||
        (p->coast_hold_launch != 0 && p->coast_hold_launch != 1))
        return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_seq_init(const amigo_seq_params *p, amigo_seq_state *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_seq_params_validate(p);
    if (st != AMIGO_OK) return st;
    memset(s, 0, sizeof *s);
    s->id = AMIGO_SEQ_IDLE;
    s->t_cond_s = NAN;
    s->t_liftoff_end_s = NAN;
    return AMIGO_OK;
}

amigo_status amigo_seq_reset(const amigo_seq_params *p, amigo_seq_state *s) { return amigo_seq_init(p, s); }

const char *amigo_seq_state_name(amigo_seq_state_id id)
{
    static const char *const n[] = {"idle", "plan", "orient", "burn", "coast", "touchdown",
                                    "settle", "upright", "science", "done", "fault"};
    return ((unsigned)id < sizeof n / sizeof n[0]) ? n[id] : "?";
}

const char *amigo_seq_reason_name(amigo_seq_reason r)
{
    static const char *const n[] = {"none", "target", "no_target", "plan_ready", "plan_failed", "plan_timeout",
                                    "oriented", "orient_timeout", "burn_done", "burn_timeout", "contact",
                                    "coast_timeout", "bounce", "at_rest", "moving", "upright_ok", "tipped",
                                    "upright_done", "upright_retry", "upright_failed", "dwell_done",
                                    "low_propellant"};
    return ((unsigned)r < sizeof n / sizeof n[0]) ? n[r] : "?";
}

static void outputs_for(amigo_seq_state_id id, amigo_seq_output *o)
{
    o->state = id;
    o->actuation = AMIGO_SEQ_ACT_OFF;
    o->target = AMIGO_SEQ_TGT_NONE;
    switch (id) {
    case AMIGO_SEQ_ORIENT: o->actuation = AMIGO_SEQ_ACT_ATTITUDE; o->target = AMIGO_SEQ_TGT_LAUNCH; break;
    case AMIGO_SEQ_BURN: o->actuation = AMIGO_SEQ_ACT_HOP_BURN; o->target = AMIGO_SEQ_TGT_LAUNCH; break;
    case AMIGO_SEQ_COAST:
    case AMIGO_SEQ_TOUCHDOWN: o->actuation = AMIGO_SEQ_ACT_ATTITUDE; o->target = AMIGO_SEQ_TGT_SITE; break;
    case AMIGO_SEQ_UPRIGHT: o->actuation = AMIGO_SEQ_ACT_UPRIGHT; o->target = AMIGO_SEQ_TGT_SITE; break;
    default: break;
    }
}

/* condition held continuously for at least hold seconds (tracks s->t_cond_s) */
static int held(amigo_seq_state *s, int cond, double t, double hold)
{
    if (!cond) { s->t_cond_s = NAN; return 0; }
    if (isnan(s->t_cond_s)) s->t_cond_s = t;
    return t - s->t_cond_s >= hold;
}

amigo_status amigo_seq_step(const amigo_seq_params *p, amigo_seq_state *s, const amigo_seq_input *in,
                            amigo_seq_output *out)
{
    if (p == NULL || s == NULL || in == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(in->t_s) || !isfinite(in->att_error_rad) || !isfinite(in->rate_radps) ||
        !isfinite(in->speed_mps) || !isfinite(in->tilt_rad) || !isfinite(in->propellant_kg))
        return AMIGO_ERR_NONFINITE;
    if (in->rate_radps < 0.0 || in->speed_mps < 0.0 || in->tilt_rad < 0.0 || in->att_error_rad < 0.0 ||
        in->propellant_kg < 0.0 || (s->started && in->t_s < s->t_last_s))
        return AMIGO_ERR_RANGE;
    amigo_seq_state n = *s;
    if (!n.started) { n.started = 1; n.t_entry_s = in->t_s; }
    n.t_last_s = in->t_s;
    const double t = in->t_s, age = t - n.t_entry_s;
    const int at_rest = in->in_contact && in->speed_mps <= p->rest_speed_mps && in->rate_radps <= p->rest_rate_radps;
    const int low_prop = in->propellant_kg < p->propellant_reserve_kg;
    amigo_seq_state_id to = n.id;
    amigo_seq_reason why = AMIGO_SEQ_R_NONE;
    /* lift-off burn (see sequencer.h): in ORIENT while not oriented, in UPRIGHT while tilted, started
       whenever the robot is in contact and none runs; the running one ends at t_liftoff_end_s */
    if (!isnan(n.t_liftoff_end_s) && t >= n.t_liftoff_end_s) n.t_liftoff_end_s = NAN;
    if (p->liftoff_burn_s > 0.0 && isnan(n.t_liftoff_end_s) && in->in_contact &&
        ((n.id == AMIGO_SEQ_ORIENT && in->att_error_rad > p->orient_tol_rad) ||
         (n.id == AMIGO_SEQ_UPRIGHT && in->tilt_rad > p->tilt_ok_rad))) {
        n.t_liftoff_end_s = t + p->liftoff_burn_s;
        n.liftoffs++;
    }
    const int lifting = !isnan(n.t_liftoff_end_s);

    switch (n.id) {
    case AMIGO_SEQ_IDLE:
        if (in->have_target && low_prop) { to = AMIGO_SEQ_FAULT; why = AMIGO_SEQ_R_LOW_PROPELLANT; }
        else if (in->have_target) { to = AMIGO_SEQ_PLAN; why = AMIGO_SEQ_R_TARGET; }
        else if (n.hops_done > 0) { to = AMIGO_SEQ_DONE; why = AMIGO_SEQ_R_NO_TARGET; }
        break;
    case AMIGO_SEQ_PLAN:
        if (low_prop) { to = AMIGO_SEQ_FAULT; why = AMIGO_SEQ_R_LOW_PROPELLANT; }
        else if (in->plan_failed) { to = AMIGO_SEQ_IDLE; why = AMIGO_SEQ_R_PLAN_FAILED; }
        else if (in->plan_ready) { to = AMIGO_SEQ_ORIENT; why = AMIGO_SEQ_R_PLAN_READY; }
        else if (age > p->plan_timeout_s) { to = AMIGO_SEQ_IDLE; why = AMIGO_SEQ_R_PLAN_TIMEOUT; }
        break;
    case AMIGO_SEQ_ORIENT:
        if (low_prop) { to = AMIGO_SEQ_FAULT; why = AMIGO_SEQ_R_LOW_PROPELLANT; }
        else if (held(&n, !lifting && in->att_error_rad <= p->orient_tol_rad && in->rate_radps <= p->orient_rate_tol_radps, t,
                      p->orient_hold_s)) { to = AMIGO_SEQ_BURN; why = AMIGO_SEQ_R_ORIENTED; }
        else if (age > p->orient_timeout_s) { to = AMIGO_SEQ_IDLE; why = AMIGO_SEQ_R_ORIENT_TIMEOUT; }
        break;
    case AMIGO_SEQ_BURN:
        if (in->burn_done) { to = AMIGO_SEQ_COAST; why = AMIGO_SEQ_R_BURN_DONE; }
        else if (age > p->burn_timeout_s) { to = AMIGO_SEQ_COAST; why = AMIGO_SEQ_R_BURN_TIMEOUT; }
        break;
    case AMIGO_SEQ_COAST:
        if (in->in_contact) { to = AMIGO_SEQ_TOUCHDOWN; why = AMIGO_SEQ_R_CONTACT; }
        else if (age > p->coast_timeout_s) { to = AMIGO_SEQ_TOUCHDOWN; why = AMIGO_SEQ_R_COAST_TIMEOUT; }
        break;
    case AMIGO_SEQ_TOUCHDOWN:
        if (!in->in_contact) { to = AMIGO_SEQ_COAST; why = AMIGO_SEQ_R_BOUNCE; n.bounces++; }
        else if (at_rest) { to = AMIGO_SEQ_SETTLE; why = AMIGO_SEQ_R_AT_REST; }
        break;
    case AMIGO_SEQ_SETTLE:
        if (!in->in_contact || in->speed_mps > 2.0 * p->rest_speed_mps || in->rate_radps > 2.0 * p->rest_rate_radps) {
            to = AMIGO_SEQ_TOUCHDOWN; why = AMIGO_SEQ_R_MOVING;
        } else if (age >= p->settle_hold_s) { /* any motion leaves SETTLE: the hold is the time in it */
            if (in->tilt_rad <= p->tilt_max_rad) { to = AMIGO_SEQ_SCIENCE; why = AMIGO_SEQ_R_UPRIGHT_OK; }
            else if (n.upright_attempts >= p->upright_max_attempts) { to = AMIGO_SEQ_FAULT; why = AMIGO_SEQ_R_UPRIGHT_FAILED; }
            else { to = AMIGO_SEQ_UPRIGHT; why = AMIGO_SEQ_R_TIPPED; n.upright_attempts++; }
        }
        break;
    case AMIGO_SEQ_UPRIGHT:
        /* the attempt's clock runs from the entry or from the last step seen out of contact, whichever is
           later (t_cond_s: last airborne step, NAN: none): a pop-up's flight never times the attempt out */
        if (!in->in_contact) n.t_cond_s = t;
        else n.t_contact_s = t;
        if (in->tilt_rad <= p->tilt_ok_rad && at_rest) { to = AMIGO_SEQ_SETTLE; why = AMIGO_SEQ_R_UPRIGHT_DONE; }
        else if (t - (isnan(n.t_cond_s) ? n.t_entry_s : n.t_cond_s) > p->upright_timeout_s ||
                 t - n.t_contact_s > p->upright_airborne_max_s) {
            if (n.upright_attempts >= p->upright_max_attempts) { to = AMIGO_SEQ_FAULT; why = AMIGO_SEQ_R_UPRIGHT_FAILED; }
            else { to = AMIGO_SEQ_UPRIGHT; why = AMIGO_SEQ_R_UPRIGHT_RETRY; n.upright_attempts++; }
        }
        break;
    case AMIGO_SEQ_SCIENCE:
        if (age >= p->science_dwell_s) { to = AMIGO_SEQ_IDLE; why = AMIGO_SEQ_R_DWELL_DONE; n.hops_done++; }
        break;
    default: /* DONE, FAULT: terminal */
        break;
    }

    amigo_seq_output o;
    memset(&o, 0, sizeof o);
    if (why != AMIGO_SEQ_R_NONE) {
        o.transitioned = 1;
        o.event.t_s = t;
        o.event.from = n.id;
        o.event.to = to;
        o.event.reason = why;
        if (to == AMIGO_SEQ_COAST && n.id == AMIGO_SEQ_BURN) n.bounces = 0;
        if (to == AMIGO_SEQ_IDLE) { n.upright_attempts = 0; n.bounces = 0; }
        n.id = to;
        n.t_entry_s = t;
        n.t_cond_s = NAN;
        n.t_liftoff_end_s = NAN;  /* a lift-off belongs to its state */
        n.t_contact_s = t;
        n.n_transitions++;
    }
    outputs_for(n.id, &o);
    if (!isnan(n.t_liftoff_end_s) && (n.id == AMIGO_SEQ_ORIENT || n.id == AMIGO_SEQ_UPRIGHT))
        o.actuation = AMIGO_SEQ_ACT_HOP_BURN;
    if (p->coast_hold_launch && (n.id == AMIGO_SEQ_COAST || n.id == AMIGO_SEQ_TOUCHDOWN)) o.target = AMIGO_SEQ_TGT_LAUNCH;
    if (p->quiet_after_touchdown && (n.id == AMIGO_SEQ_TOUCHDOWN || (n.id == AMIGO_SEQ_COAST && n.bounces > 0)))
        o.actuation = AMIGO_SEQ_ACT_OFF;
    *s = n;
    *out = o;
    return o.transitioned ? AMIGO_INFO_EVENT : AMIGO_OK;
}

static int q_ok(const double q[4]) { return isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) && isfinite(q[3]); }

amigo_status amigo_seq_launch_attitude(const double q_AB[4], const double dir_A[3], double q_AT[4])
{
    if (q_AB == NULL || dir_A == NULL || q_AT == NULL) return AMIGO_ERR_NULL;
    if (!q_ok(q_AB) || !amigo_v3_isfinite(dir_A)) return AMIGO_ERR_NONFINITE;
    double q[4] = {q_AB[0], q_AB[1], q_AB[2], q_AB[3]}, d[3] = {dir_A[0], dir_A[1], dir_A[2]};
    if (!(amigo_q_normalize(q) > 0.0) || !(amigo_v3_normalize(d) > 0.0)) return AMIGO_ERR_RANGE;
    const double ez[3] = {0.0, 0.0, 1.0};
    double z_A[3], axis[3], qr[4];
    amigo_q_rotate(z_A, q, ez);
    amigo_v3_cross(axis, z_A, d);
    const double c = amigo_v3_dot(z_A, d);
    if (c < -1.0 + 1e-12) {  /* antiparallel: half turn about body +x (any axis normal to z works) */
        const double ex[3] = {1.0, 0.0, 0.0};
        amigo_q_rotate(axis, q, ex);
        qr[0] = axis[0]; qr[1] = axis[1]; qr[2] = axis[2]; qr[3] = 0.0;
    } else {  /* shortest arc: q = [z x d, 1 + z.d] normalised (half-angle form) */
        qr[0] = axis[0]; qr[1] = axis[1]; qr[2] = axis[2]; qr[3] = 1.0 + c;
    }
    amigo_q_normalize(qr);
    double out[4];
    amigo_q_mul(out, qr, q);
    amigo_q_normalize(out);
    for (int i = 0; i < 4; ++i) q_AT[i] = out[i];
    return AMIGO_OK;
}

amigo_status amigo_seq_attitude_error(const double q_AB[4], const double q_AT[4], double *err_rad)
{
    if (q_AB == NULL || q_AT == NULL || err_rad == NULL) return AMIGO_ERR_NULL;
    if (!q_ok(q_AB) || !q_ok(q_AT)) return AMIGO_ERR_NONFINITE;
    double a[4] = {q_AB[0], q_AB[1], q_AB[2], q_AB[3]}, b[4] = {q_AT[0], q_AT[1], q_AT[2], q_AT[3]}, bc[4], e[4];
    if (!(amigo_q_normalize(a) > 0.0) || !(amigo_q_normalize(b) > 0.0)) return AMIGO_ERR_RANGE;
    amigo_q_conj(bc, b);
    amigo_q_mul(e, bc, a);
    const double v = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    *err_rad = 2.0 * atan2(v, fabs(e[3]));  /* accurate near 0 and pi, unlike acos */
    return AMIGO_OK;
}

amigo_status amigo_seq_tilt(const double q_AB[4], const double n_A[3], double *tilt_rad)
{
    if (q_AB == NULL || n_A == NULL || tilt_rad == NULL) return AMIGO_ERR_NULL;
    if (!q_ok(q_AB) || !amigo_v3_isfinite(n_A)) return AMIGO_ERR_NONFINITE;
    double q[4] = {q_AB[0], q_AB[1], q_AB[2], q_AB[3]}, n[3] = {n_A[0], n_A[1], n_A[2]};
    if (!(amigo_q_normalize(q) > 0.0) || !(amigo_v3_normalize(n) > 0.0)) return AMIGO_ERR_RANGE;
    const double ez[3] = {0.0, 0.0, 1.0};
    double z_A[3], x[3];
    amigo_q_rotate(z_A, q, ez);
    amigo_v3_cross(x, z_A, n);
    *tilt_rad = atan2(amigo_v3_norm(x), amigo_v3_dot(z_A, n));
    return AMIGO_OK;
}
