/* Tests of sequencer.h: the hop state machine. Reference: the transition table in sequencer.h.
 * Each scenario drives the inputs step by step and checks the exact sequence of (from, to, reason)
 * events and the outputs per state; timers are checked at their thresholds (one step before / at).
 * No floating-point tolerances: the machine only compares inputs with thresholds.
 * The attitude helpers (launch attitude, attitude error, tilt) are checked against closed forms
 * (rotations by known angles about known axes) to 1e-12 rad / 1e-12 (a few ulps of the unit-quaternion
 * arithmetic on O(1) values; the results are exact rotations, so any real error is O(1)). */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_gnc/sequencer.h"

#define AMIGO_PI_TEST 3.14159265358979323846

typedef struct rec {
    amigo_seq_event ev[64];
    int n;
} rec;

static amigo_seq_input base_input(double t)
{
    amigo_seq_input in;
    memset(&in, 0, sizeof in);
    in.t_s = t;
    in.att_error_rad = 1.0;
    in.rate_radps = 0.01;
    in.propellant_kg = 0.01;
    return in;
}

static amigo_seq_output step(const amigo_seq_params *p, amigo_seq_state *s, const amigo_seq_input *in, rec *r)
{
    amigo_seq_output o;
    amigo_status st = amigo_seq_step(p, s, in, &o);
    ck_assert(st == AMIGO_OK || st == AMIGO_INFO_EVENT);
    ck_assert_int_eq(st == AMIGO_INFO_EVENT, o.transitioned);
    if (o.transitioned) {
        ck_assert(r->n < 64);
        r->ev[r->n++] = o.event;
        ck_assert(o.event.t_s == in->t_s);
    }
    ck_assert_int_eq(o.state, s->id);
    return o;
}

static void expect(const rec *r, int i, amigo_seq_state_id from, amigo_seq_state_id to, amigo_seq_reason why)
{
    ck_assert_msg(i < r->n, "missing event %d", i);
    ck_assert_msg(r->ev[i].from == from && r->ev[i].to == to && r->ev[i].reason == why,
                  "event %d: %s -> %s (%s), expected %s -> %s (%s)", i, amigo_seq_state_name(r->ev[i].from),
                  amigo_seq_state_name(r->ev[i].to), amigo_seq_reason_name(r->ev[i].reason), amigo_seq_state_name(from),
                  amigo_seq_state_name(to), amigo_seq_reason_name(why));
}

START_TEST(full_hop_with_bounce_tip_and_upright)
{
    amigo_seq_params p = amigo_seq_params_default();
    amigo_seq_state s;
    ck_assert_int_eq(amigo_seq_init(&p, &s), AMIGO_OK);
    rec r = {.n = 0};
    double t = 0.0;
    amigo_seq_input in = base_input(t);
    amigo_seq_output o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_IDLE); /* no target, no hop yet: stays idle */
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_OFF);
    in.have_target = 1;
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_PLAN);
    in.plan_ready = 1;
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_ORIENT);
    ck_assert(o.actuation == AMIGO_SEQ_ACT_ATTITUDE && o.target == AMIGO_SEQ_TGT_LAUNCH);
    /* oriented: must hold orient_hold_s */
    in.att_error_rad = 0.01;
    in.rate_radps = 1e-4;
    double t_ok = t + 1;
    for (in.t_s = t_ok; in.t_s < t_ok + p.orient_hold_s; in.t_s += 1.0) {
        o = step(&p, &s, &in, &r);
        ck_assert_int_eq(o.state, AMIGO_SEQ_ORIENT);
    }
    o = step(&p, &s, &in, &r); /* at exactly hold */
    ck_assert_int_eq(o.state, AMIGO_SEQ_BURN);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    t = in.t_s;
    in.burn_done = 1;
    in.t_s = t += 200;
    o = step(&p, &s, &in, &r);
    ck_assert(o.state == AMIGO_SEQ_COAST && o.target == AMIGO_SEQ_TGT_SITE && o.actuation == AMIGO_SEQ_ACT_ATTITUDE);
    in.burn_done = 0;
    in.plan_ready = 0;
    in.have_target = 0;
    in.in_contact = 1;
    in.speed_mps = 0.03;
    in.t_s = t += 800;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_TOUCHDOWN);
    in.in_contact = 0; /* bounce */
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_COAST);
    ck_assert_int_eq(s.bounces, 1);
    in.in_contact = 1;
    in.t_s = t += 50;
    step(&p, &s, &in, &r);
    /* comes to rest tipped over */
    in.speed_mps = 1e-4;
    in.rate_radps = 1e-4;
    in.tilt_rad = 1.5;
    in.t_s = t += 10;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_SETTLE);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_OFF);
    in.t_s = t += p.settle_hold_s - 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_SETTLE);
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r); /* settle_hold_s after entering SETTLE */
    ck_assert_int_eq(o.state, AMIGO_SEQ_UPRIGHT);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_UPRIGHT);
    ck_assert_int_eq(s.upright_attempts, 1);
    /* the manoeuvre works */
    in.tilt_rad = 0.05;
    in.t_s = t += 100;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_SETTLE);
    in.t_s = t += 1;
    step(&p, &s, &in, &r);
    in.t_s = t += p.settle_hold_s;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_SCIENCE);
    in.t_s = t += p.science_dwell_s;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_IDLE);
    ck_assert_int_eq(s.hops_done, 1);
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_DONE);
    in.have_target = 1;
    in.t_s = t += 1;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_DONE); /* terminal */

    int i = 0;
    expect(&r, i++, AMIGO_SEQ_IDLE, AMIGO_SEQ_PLAN, AMIGO_SEQ_R_TARGET);
    expect(&r, i++, AMIGO_SEQ_PLAN, AMIGO_SEQ_ORIENT, AMIGO_SEQ_R_PLAN_READY);
    expect(&r, i++, AMIGO_SEQ_ORIENT, AMIGO_SEQ_BURN, AMIGO_SEQ_R_ORIENTED);
    expect(&r, i++, AMIGO_SEQ_BURN, AMIGO_SEQ_COAST, AMIGO_SEQ_R_BURN_DONE);
    expect(&r, i++, AMIGO_SEQ_COAST, AMIGO_SEQ_TOUCHDOWN, AMIGO_SEQ_R_CONTACT);
    expect(&r, i++, AMIGO_SEQ_TOUCHDOWN, AMIGO_SEQ_COAST, AMIGO_SEQ_R_BOUNCE);
    expect(&r, i++, AMIGO_SEQ_COAST, AMIGO_SEQ_TOUCHDOWN, AMIGO_SEQ_R_CONTACT);
    expect(&r, i++, AMIGO_SEQ_TOUCHDOWN, AMIGO_SEQ_SETTLE, AMIGO_SEQ_R_AT_REST);
    expect(&r, i++, AMIGO_SEQ_SETTLE, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_R_TIPPED);
    expect(&r, i++, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_SETTLE, AMIGO_SEQ_R_UPRIGHT_DONE);
    expect(&r, i++, AMIGO_SEQ_SETTLE, AMIGO_SEQ_SCIENCE, AMIGO_SEQ_R_UPRIGHT_OK);
    expect(&r, i++, AMIGO_SEQ_SCIENCE, AMIGO_SEQ_IDLE, AMIGO_SEQ_R_DWELL_DONE);
    expect(&r, i++, AMIGO_SEQ_IDLE, AMIGO_SEQ_DONE, AMIGO_SEQ_R_NO_TARGET);
    ck_assert_int_eq(r.n, i);
    ck_assert_int_eq(s.n_transitions, i);
    ck_assert_int_eq(amigo_seq_reset(&p, &s), AMIGO_OK);
    ck_assert(s.id == AMIGO_SEQ_IDLE && s.hops_done == 0);
}
END_TEST

START_TEST(failures_timeouts_and_retries)
{
    amigo_seq_params p = amigo_seq_params_default();
    amigo_seq_state s;
    rec r = {.n = 0};
    amigo_seq_init(&p, &s);
    double t = 0;
    amigo_seq_input in = base_input(t);
    in.have_target = 1;
    step(&p, &s, &in, &r);                       /* idle -> plan */
    in.plan_failed = 1;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* plan -> idle (failed) */
    in.plan_failed = 0;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* idle -> plan */
    in.t_s = t += p.plan_timeout_s;              /* at the timeout: not yet */
    step(&p, &s, &in, &r);
    ck_assert_int_eq(s.id, AMIGO_SEQ_PLAN);
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* plan -> idle (timeout) */
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* idle -> plan */
    in.plan_ready = 1;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* plan -> orient */
    in.t_s = t += p.orient_timeout_s + 1;
    step(&p, &s, &in, &r);                       /* orient -> idle (timeout) */
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* idle -> plan */
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* plan -> orient */
    in.att_error_rad = 0.0;
    in.rate_radps = 0.0;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);
    in.t_s = t += p.orient_hold_s;
    step(&p, &s, &in, &r);                       /* orient -> burn */
    in.t_s = t += p.burn_timeout_s + 1;
    step(&p, &s, &in, &r);                       /* burn -> coast (timeout) */
    in.t_s = t += p.coast_timeout_s + 1;
    step(&p, &s, &in, &r);                       /* coast -> touchdown (timeout) */
    in.in_contact = 1;
    in.tilt_rad = 1.5;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* touchdown -> settle */
    in.speed_mps = 1.0;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* settle -> touchdown (moving) */
    in.speed_mps = 0.0;
    in.t_s = t += 1;
    step(&p, &s, &in, &r);                       /* touchdown -> settle */
    in.t_s = t += p.settle_hold_s;
    step(&p, &s, &in, &r);                       /* settle -> upright (attempt 1) */
    for (int k = 2; k <= p.upright_max_attempts; ++k) {
        in.t_s = t += p.upright_timeout_s + 1;
        step(&p, &s, &in, &r);                   /* upright -> upright (retry) */
        ck_assert_int_eq(s.upright_attempts, k);
    }
    in.t_s = t += p.upright_timeout_s + 1;
    step(&p, &s, &in, &r);                       /* upright -> fault */
    ck_assert_int_eq(s.id, AMIGO_SEQ_FAULT);
    const amigo_seq_reason want[] = {
        AMIGO_SEQ_R_TARGET, AMIGO_SEQ_R_PLAN_FAILED, AMIGO_SEQ_R_TARGET, AMIGO_SEQ_R_PLAN_TIMEOUT,
        AMIGO_SEQ_R_TARGET, AMIGO_SEQ_R_PLAN_READY, AMIGO_SEQ_R_ORIENT_TIMEOUT, AMIGO_SEQ_R_TARGET,
        AMIGO_SEQ_R_PLAN_READY, AMIGO_SEQ_R_ORIENTED, AMIGO_SEQ_R_BURN_TIMEOUT, AMIGO_SEQ_R_COAST_TIMEOUT,
        AMIGO_SEQ_R_AT_REST, AMIGO_SEQ_R_MOVING, AMIGO_SEQ_R_AT_REST, AMIGO_SEQ_R_TIPPED,
        AMIGO_SEQ_R_UPRIGHT_RETRY, AMIGO_SEQ_R_UPRIGHT_RETRY, AMIGO_SEQ_R_UPRIGHT_FAILED};
    ck_assert_int_eq(r.n, (int)(sizeof want / sizeof want[0]));
    for (int i = 0; i < r.n; ++i)
        ck_assert_msg(r.ev[i].reason == want[i], "event %d: %s, expected %s", i, amigo_seq_reason_name(r.ev[i].reason),
                      amigo_seq_reason_name(want[i]));
    /* low propellant refuses a new hop */
    amigo_seq_init(&p, &s);
    r.n = 0;
    in = base_input(0);
    in.have_target = 1;
    in.propellant_kg = 0.5 * p.propellant_reserve_kg;
    step(&p, &s, &in, &r);
    expect(&r, 0, AMIGO_SEQ_IDLE, AMIGO_SEQ_FAULT, AMIGO_SEQ_R_LOW_PROPELLANT);
    /* and mid-orient */
    amigo_seq_init(&p, &s);
    r.n = 0;
    in.propellant_kg = 0.01;
    step(&p, &s, &in, &r);
    in.plan_ready = 1;
    in.t_s = 1;
    step(&p, &s, &in, &r);
    in.propellant_kg = 0.0;
    in.t_s = 2;
    step(&p, &s, &in, &r);
    expect(&r, 2, AMIGO_SEQ_ORIENT, AMIGO_SEQ_FAULT, AMIGO_SEQ_R_LOW_PROPELLANT);
}
END_TEST

START_TEST(names_params_and_negative_statuses)
{
    ck_assert_str_eq(amigo_seq_state_name(AMIGO_SEQ_UPRIGHT), "upright");
    ck_assert_str_eq(amigo_seq_state_name((amigo_seq_state_id)99), "?");
    ck_assert_str_eq(amigo_seq_reason_name(AMIGO_SEQ_R_LOW_PROPELLANT), "low_propellant");
    ck_assert_str_eq(amigo_seq_reason_name((amigo_seq_reason)99), "?");
    amigo_seq_params p = amigo_seq_params_default();
    ck_assert_int_eq(amigo_seq_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_seq_params_validate(NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 14; ++c) {
        amigo_seq_params q = amigo_seq_params_default();
        switch (c) {
        case 0: q.plan_timeout_s = 0; break;
        case 1: q.orient_tol_rad = NAN; break;
        case 2: q.orient_hold_s = -1; break;
        case 3: q.tilt_max_rad = 4.0; break;
        case 4: q.tilt_ok_rad = q.tilt_max_rad * 2; break;
        case 5: q.upright_max_attempts = 0; break;
        case 6: q.science_dwell_s = -1; break;
        case 7: q.propellant_reserve_kg = -1; break;
        case 8: q.rest_speed_mps = 0; break;
        case 9: q.liftoff_burn_s = -1.0; break;
        case 10: q.quiet_after_touchdown = 2; break;
        case 11: q.coast_hold_launch = -1; break;
        case 12: q.upright_airborne_max_s = 0.0; break;
        default: q.burn_timeout_s = INFINITY; break;
        }
        ck_assert_msg(amigo_seq_params_validate(&q) == AMIGO_ERR_PARAM, "case %d", c);
        amigo_seq_state s;
        ck_assert_int_eq(amigo_seq_init(&q, &s), AMIGO_ERR_PARAM);
    }
    amigo_seq_state s;
    ck_assert_int_eq(amigo_seq_init(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_init(&p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_reset(&p, NULL), AMIGO_ERR_NULL);
    amigo_seq_init(&p, &s);
    amigo_seq_input in = base_input(10.0);
    amigo_seq_output o;
    ck_assert_int_eq(amigo_seq_step(&p, &s, &in, &o), AMIGO_OK);
    amigo_seq_state s0 = s;
    amigo_seq_output ref;
    memset(&o, 0x11, sizeof o);
    ref = o;
    ck_assert_int_eq(amigo_seq_step(NULL, &s, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_step(&p, NULL, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_step(&p, &s, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_step(&p, &s, &in, NULL), AMIGO_ERR_NULL);
    amigo_seq_input b = in;
    b.rate_radps = NAN;
    ck_assert_int_eq(amigo_seq_step(&p, &s, &b, &o), AMIGO_ERR_NONFINITE);
    b = in;
    b.t_s = INFINITY;
    ck_assert_int_eq(amigo_seq_step(&p, &s, &b, &o), AMIGO_ERR_NONFINITE);
    b = in;
    b.t_s = 9.0; /* backwards */
    ck_assert_int_eq(amigo_seq_step(&p, &s, &b, &o), AMIGO_ERR_RANGE);
    b = in;
    b.speed_mps = -1.0;
    ck_assert_int_eq(amigo_seq_step(&p, &s, &b, &o), AMIGO_ERR_RANGE);
    b = in;
    b.propellant_kg = -1.0;
    ck_assert_int_eq(amigo_seq_step(&p, &s, &b, &o), AMIGO_ERR_RANGE);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
    ck_assert(memcmp(&o, &ref, sizeof o) == 0);
}
END_TEST


/* Lift-off (liftoff_burn_s > 0): ORIENT in contact and not oriented -> HOP_BURN for liftoff_burn_s,
   no orient hold while lifting, re-armed on the next contact; UPRIGHT in contact and tilted -> lift-off. */
/* UPRIGHT's attempt clock runs from the later of the entry and the last step out of contact: a pop-up
 * still airborne after upright_timeout_s does not time out; the attempt times out upright_timeout_s
 * after the robot is back in contact (checked one step before and at the threshold, "> timeout"). */
START_TEST(upright_clock_from_contact)
{
    amigo_seq_params p = amigo_seq_params_default();
    amigo_seq_state s;
    ck_assert_int_eq(amigo_seq_init(&p, &s), AMIGO_OK);
    rec r = {.n = 0};
    amigo_seq_input in = base_input(0.0);
    s.id = AMIGO_SEQ_SETTLE; /* tipped at rest at a site */
    s.started = 1;
    in.in_contact = 1; in.speed_mps = 0.0; in.rate_radps = 0.0; in.tilt_rad = 1.5;
    in.t_s = p.settle_hold_s;
    amigo_seq_output o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_UPRIGHT);
    ck_assert_int_eq(s.upright_attempts, 1);
    const double t0 = in.t_s;
    in.in_contact = 0; in.speed_mps = 0.02; in.tilt_rad = 0.05;  /* popped up, upright in flight */
    for (double t = t0 + 1.0; t <= t0 + 3.0 * p.upright_timeout_s; t += 1.0) { /* 1800 s < airborne max 3600 s */
        in.t_s = t;
        o = step(&p, &s, &in, &r);
        ck_assert_int_eq(o.state, AMIGO_SEQ_UPRIGHT);
    }
    ck_assert_int_eq(s.upright_attempts, 1);              /* airborne: no retry */
    const double t_air = in.t_s;
    in.in_contact = 1; in.tilt_rad = 1.0; in.speed_mps = 0.01; /* down tipped, still moving */
    in.t_s = t_air + p.upright_timeout_s; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.transitioned, 0);
    in.t_s = t_air + p.upright_timeout_s + 0.5; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.transitioned, 1);
    expect(&r, 1, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_R_UPRIGHT_RETRY);
    ck_assert_int_eq(s.upright_attempts, 2);
    /* second attempt: airborne again, then down upright at rest: done */
    in.in_contact = 0; in.t_s += 2.0 * p.upright_timeout_s; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_UPRIGHT);
    in.in_contact = 1; in.tilt_rad = 0.05; in.speed_mps = 0.0; in.t_s += 1.0; o = step(&p, &s, &in, &r);
    expect(&r, 2, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_SETTLE, AMIGO_SEQ_R_UPRIGHT_DONE);
    ck_assert_int_eq(r.n, 3);
    /* an attempt airborne for good ends upright_airborne_max_s after the last contact */
    ck_assert_int_eq(amigo_seq_init(&p, &s), AMIGO_OK);
    r.n = 0;
    s.id = AMIGO_SEQ_SETTLE;
    s.started = 1;
    in.in_contact = 1; in.speed_mps = 0.0; in.tilt_rad = 1.5; in.t_s = p.settle_hold_s;
    step(&p, &s, &in, &r);                                   /* settle -> upright */
    const double te = in.t_s;
    in.in_contact = 0; in.speed_mps = 0.05;
    in.t_s = te + 1.0; o = step(&p, &s, &in, &r);          /* last contact: te (the entry) */
    in.t_s = te + p.upright_airborne_max_s; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.transitioned, 0);
    in.t_s = te + p.upright_airborne_max_s + 0.5; o = step(&p, &s, &in, &r);
    expect(&r, 1, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_UPRIGHT, AMIGO_SEQ_R_UPRIGHT_RETRY);
}
END_TEST

START_TEST(liftoff_in_orient_and_upright)
{
    amigo_seq_params p = amigo_seq_params_default();
    p.liftoff_burn_s = 60.0;
    amigo_seq_state s;
    ck_assert_int_eq(amigo_seq_init(&p, &s), AMIGO_OK);
    rec r = {.n = 0};
    amigo_seq_input in = base_input(0.0);
    in.in_contact = 1;
    in.have_target = 1;
    step(&p, &s, &in, &r);               /* IDLE -> PLAN */
    in.t_s = 1.0; in.plan_ready = 1;
    amigo_seq_output o = step(&p, &s, &in, &r);  /* PLAN -> ORIENT */
    ck_assert_int_eq(o.state, AMIGO_SEQ_ORIENT);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_ATTITUDE);
    in.t_s = 2.0; in.plan_ready = 0;     /* in contact, error 1 rad > tol: lift-off starts */
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    ck_assert_int_eq(o.target, AMIGO_SEQ_TGT_LAUNCH);
    ck_assert_int_eq(s.liftoffs, 1);
    in.in_contact = 0; in.att_error_rad = 0.0; in.rate_radps = 0.0;  /* airborne and oriented while lifting */
    for (double t = 3.0; t < 62.0; t += 1.0) {
        in.t_s = t;
        o = step(&p, &s, &in, &r);
        ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
        ck_assert_int_eq(o.state, AMIGO_SEQ_ORIENT);   /* no hold counted during the lift-off */
    }
    in.t_s = 62.0;                       /* lift-off over at 2 + 60 */
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_ATTITUDE);
    in.t_s = 71.9;
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_ORIENT);  /* held 9.9 s < orient_hold_s */
    in.att_error_rad = 1.0; in.in_contact = 1; in.t_s = 80.0;   /* came down unturned: lift-off again */
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    ck_assert_int_eq(s.liftoffs, 2);
    in.in_contact = 0; in.att_error_rad = 0.0;
    for (double t = 81.0; t <= 150.0; t += 1.0) { in.t_s = t; o = step(&p, &s, &in, &r); }
    ck_assert_int_eq(o.state, AMIGO_SEQ_BURN);    /* 140 + hold 10 */
    expect(&r, 2, AMIGO_SEQ_ORIENT, AMIGO_SEQ_BURN, AMIGO_SEQ_R_ORIENTED);
    ck_assert(r.ev[2].t_s == 150.0);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    /* straight to a tipped rest: BURN -> COAST -> TOUCHDOWN -> SETTLE -> UPRIGHT */
    in.burn_done = 1; in.t_s = 151.0; step(&p, &s, &in, &r);
    in.burn_done = 0; in.in_contact = 1; in.t_s = 152.0; step(&p, &s, &in, &r);
    in.speed_mps = 0.0; in.rate_radps = 0.0; in.tilt_rad = 1.0; in.t_s = 153.0; step(&p, &s, &in, &r);
    in.t_s = 153.0 + p.settle_hold_s; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_UPRIGHT);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_UPRIGHT);  /* no lift-off in the transition step */
    in.t_s += 1.0; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    ck_assert_int_eq(o.target, AMIGO_SEQ_TGT_SITE);
    ck_assert_int_eq(s.liftoffs, 3);
    const double t_end = in.t_s + p.liftoff_burn_s;
    in.in_contact = 0; in.speed_mps = 0.01;
    in.t_s = t_end - 0.5; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_HOP_BURN);
    in.t_s = t_end; o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_UPRIGHT);
    in.in_contact = 1; in.tilt_rad = 0.05; in.speed_mps = 0.0; in.t_s += 1.0;  /* down upright: no lift-off */
    o = step(&p, &s, &in, &r);
    ck_assert_int_eq(o.state, AMIGO_SEQ_SETTLE);
    ck_assert_int_eq(s.liftoffs, 3);
    /* liftoff_burn_s = 0: the original machine never lifts off */
    amigo_seq_params q = amigo_seq_params_default();
    ck_assert(q.liftoff_burn_s == 0.0);
    amigo_seq_init(&q, &s);
    r.n = 0;
    in = base_input(0.0); in.in_contact = 1; in.have_target = 1;
    step(&q, &s, &in, &r);
    in.t_s = 1.0; in.plan_ready = 1; step(&q, &s, &in, &r);
    in.t_s = 2.0; o = step(&q, &s, &in, &r);
    ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_ATTITUDE);
    ck_assert_int_eq(s.liftoffs, 0);
}
END_TEST

/* quiet_after_touchdown: OFF in TOUCHDOWN and in COAST after a bounce, ATTITUDE in the first COAST;
   coast_hold_launch: target LAUNCH in COAST and TOUCHDOWN instead of SITE */
START_TEST(quiet_after_touchdown)
{
    for (int quiet = 0; quiet <= 1; ++quiet) {
        amigo_seq_params p = amigo_seq_params_default();
        p.quiet_after_touchdown = quiet;
        p.coast_hold_launch = quiet;
        const amigo_seq_target tgt = quiet ? AMIGO_SEQ_TGT_LAUNCH : AMIGO_SEQ_TGT_SITE;
        amigo_seq_state s;
        ck_assert_int_eq(amigo_seq_init(&p, &s), AMIGO_OK);
        rec r = {.n = 0};
        amigo_seq_input in = base_input(0.0);
        in.have_target = 1;
        step(&p, &s, &in, &r);
        in.t_s = 1.0; in.plan_ready = 1; step(&p, &s, &in, &r);
        in.plan_ready = 0; in.att_error_rad = 0.0; in.rate_radps = 0.0;
        in.t_s = 2.0; step(&p, &s, &in, &r);
        in.t_s = 2.0 + p.orient_hold_s; step(&p, &s, &in, &r);   /* -> BURN */
        in.burn_done = 1; in.t_s += 1.0;
        amigo_seq_output o = step(&p, &s, &in, &r);              /* -> COAST */
        ck_assert_int_eq(o.state, AMIGO_SEQ_COAST);
        ck_assert_int_eq(o.actuation, AMIGO_SEQ_ACT_ATTITUDE);
        ck_assert_int_eq(o.target, tgt);
        in.burn_done = 0; in.in_contact = 1; in.rate_radps = 0.1; in.t_s += 1.0;
        o = step(&p, &s, &in, &r);                                /* -> TOUCHDOWN */
        ck_assert_int_eq(o.state, AMIGO_SEQ_TOUCHDOWN);
        ck_assert_int_eq(o.actuation, quiet ? AMIGO_SEQ_ACT_OFF : AMIGO_SEQ_ACT_ATTITUDE);
        in.in_contact = 0; in.t_s += 1.0;
        o = step(&p, &s, &in, &r);                                /* bounce -> COAST */
        ck_assert_int_eq(o.state, AMIGO_SEQ_COAST);
        ck_assert_int_eq(s.bounces, 1);
        ck_assert_int_eq(o.actuation, quiet ? AMIGO_SEQ_ACT_OFF : AMIGO_SEQ_ACT_ATTITUDE);
        ck_assert_int_eq(o.target, tgt);
    }
}
END_TEST

static int close_to(double x, double ref, double tol) { return fabs(x - ref) <= tol; }

START_TEST(attitude_helpers)
{
    const double id[4] = {0, 0, 0, 1};
    /* launch attitude from identity to a direction 0.3 rad from +z in the x-z plane: rotation by 0.3
       about +y; error between them 0.3, tilt of the result to +z 0.3 */
    const double d[3] = {sin(0.3) * 2.0, 0.0, cos(0.3) * 2.0};   /* not normalised on purpose */
    double q[4], e = -1, tl = -1;
    ck_assert_int_eq(amigo_seq_launch_attitude(id, d, q), AMIGO_OK);
    ck_assert(close_to(q[0], 0.0, 1e-12) && close_to(q[1], sin(0.15), 1e-12) && close_to(q[2], 0.0, 1e-12) &&
              close_to(q[3], cos(0.15), 1e-12));
    ck_assert_int_eq(amigo_seq_attitude_error(id, q, &e), AMIGO_OK);
    ck_assert(close_to(e, 0.3, 1e-12));
    const double nz[3] = {0, 0, 3.0};
    ck_assert_int_eq(amigo_seq_tilt(q, nz, &tl), AMIGO_OK);
    ck_assert(close_to(tl, 0.3, 1e-12));
    /* from a yawed attitude (0.7 rad about z) to body z's own direction: unchanged (no yaw added) */
    const double qy[4] = {0, 0, sin(0.35), cos(0.35)};
    ck_assert_int_eq(amigo_seq_launch_attitude(qy, nz, q), AMIGO_OK);
    for (int i = 0; i < 4; ++i) ck_assert(close_to(q[i], qy[i], 1e-12));
    /* antiparallel: half turn, error pi, tilt of the result to -z 0 */
    const double mz[3] = {0, 0, -1};
    ck_assert_int_eq(amigo_seq_launch_attitude(id, mz, q), AMIGO_OK);
    ck_assert_int_eq(amigo_seq_attitude_error(id, q, &e), AMIGO_OK);
    ck_assert(close_to(e, AMIGO_PI_TEST, 1e-12));
    ck_assert_int_eq(amigo_seq_tilt(q, mz, &tl), AMIGO_OK);
    ck_assert(close_to(tl, 0.0, 1e-7));   /* atan2 of a ~1e-16 cross product: exact to rounding */
    ck_assert_int_eq(amigo_seq_tilt(id, mz, &tl), AMIGO_OK);
    ck_assert(close_to(tl, AMIGO_PI_TEST, 1e-12));
    /* error ignores the quaternion sign; non-unit inputs are normalised */
    const double qn[4] = {0, 0, -2 * sin(0.35), -2 * cos(0.35)};
    ck_assert_int_eq(amigo_seq_attitude_error(qy, qn, &e), AMIGO_OK);
    ck_assert(close_to(e, 0.0, 1e-7));
    ck_assert_int_eq(amigo_seq_attitude_error(id, qy, &e), AMIGO_OK);
    ck_assert(close_to(e, 0.7, 1e-12));
    /* negative statuses; outputs untouched */
    const double zq[4] = {0, 0, 0, 0}, zv[3] = {0, 0, 0}, nq[4] = {NAN, 0, 0, 1}, nv[3] = {0, NAN, 1};
    double keep[4] = {7, 7, 7, 7}, ke = 7;
    ck_assert_int_eq(amigo_seq_launch_attitude(NULL, d, keep), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_launch_attitude(id, NULL, keep), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_launch_attitude(id, d, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_launch_attitude(nq, d, keep), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_seq_launch_attitude(id, nv, keep), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_seq_launch_attitude(zq, d, keep), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_seq_launch_attitude(id, zv, keep), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_seq_attitude_error(NULL, id, &ke), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_attitude_error(id, NULL, &ke), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_attitude_error(id, id, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_attitude_error(nq, id, &ke), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_seq_attitude_error(id, zq, &ke), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_seq_tilt(NULL, nz, &ke), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_tilt(id, NULL, &ke), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_tilt(id, nz, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_seq_tilt(id, nv, &ke), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_seq_tilt(zq, nz, &ke), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_seq_tilt(id, zv, &ke), AMIGO_ERR_RANGE);
    for (int i = 0; i < 4; ++i) ck_assert(keep[i] == 7);
    ck_assert(ke == 7);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("sequencer");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, full_hop_with_bounce_tip_and_upright);
    tcase_add_test(tc, failures_timeouts_and_retries);
    tcase_add_test(tc, names_params_and_negative_statuses);
    tcase_add_test(tc, liftoff_in_orient_and_upright);
    tcase_add_test(tc, upright_clock_from_contact);
    tcase_add_test(tc, attitude_helpers);
    tcase_add_test(tc, quiet_after_touchdown);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
