/*
 * A speed controller end to end, in C only: the speed-scheduled gait of the
 * `triangular` model drives its reduced-order plant.
 *
 * Every control tick (CONTROL_RATE_HZ) the schedule turns a speed and the phase it keeps
 * into the actuator torques u, and the plant (the reduced equations of motion, with the
 * forward speed as a state) advances one implicit-midpoint step under them. The loop is
 * closed on the speed: once per stroke (each time the gait's phase wraps) the mean speed
 * of that stroke is compared with the command, and a PI correction moves the speed the
 * schedule is asked for (feedforward from the command, feedback from the measured mean;
 * the mean over a whole stroke does not see the speed's ripple at twice the stroke
 * frequency). The command is 0.2 m/s, steps to 0.4 m/s at t = 30 s, and the run ends at
 * t = 60 s; at PRINT_RATE_HZ the example prints one CSV line `t,v_cmd,v` (s, m/s, m/s;
 * v is the plant's instantaneous speed).
 *
 * The plant stands in for the robot: on a real board the same loop would send u (or the
 * joint references the schedule also gives) to the actuators and measure the speed.
 *
 * The two headers come from wingc (the Makefile makes them; docs/controllers.md):
 *   triangular_plant.h     wingc compile triangular --modes R --real REAL --c ...
 *   triangular_schedule.h  wingc gait schedule triangular --modes R --real REAL ...
 * The schedule refuses to compile against a plant of another model.
 *
 * Everything lives in static storage owned by this file (no heap), so the image's RAM
 * use is what `arm-none-eabi-size` reports as data + bss, plus the stack.
 */
#include "board.h"
#include "csv.h"

#include "triangular_plant.h"
#include "triangular_schedule.h"

/* The schedule and the plant must use the same number type. */
typedef char schedule_and_plant_share_real[(sizeof(triangular_schedule_real) == sizeof(triangular_plant_real)) ? 1 : -1];

typedef triangular_plant_real real;

#define CONTROL_RATE_HZ 50
#ifndef PRINT_RATE_HZ
#define PRINT_RATE_HZ 10
#endif
/* at most one line a tick: a faster print rate would divide by zero below */
#if PRINT_RATE_HZ > CONTROL_RATE_HZ || PRINT_RATE_HZ < 1
#error "PRINT_RATE_HZ must be from 1 to CONTROL_RATE_HZ"
#endif
#define STEP_TIME_S 30
#define END_TIME_S 60
#define V_CMD_BEFORE 0.2
#define V_CMD_AFTER 0.4
/* digits after the point of the printed speeds */
#define SPEED_DECIMALS 6
/* PI gains of the per-stroke speed loop: the proportional part is dimensionless (m/s of
   schedule speed per m/s of error), the integral part per second of accumulated error */
#ifndef SPEED_KP
#define SPEED_KP 1.0
#endif
#ifndef SPEED_BAND
#define SPEED_BAND 0.05
#endif
#ifndef SPEED_KI
#define SPEED_KI 0.2
#endif

static triangular_plant_state plant;
static triangular_plant_workspace workspace;
static real u[TRIANGULAR_SCHEDULE_NU];
static real joint_ref[TRIANGULAR_SCHEDULE_NJ];

/* The per-stroke speed loop: the integral of the error and this stroke's running sums. */
typedef struct {
    real integral;   /* m/s: the integral part of the correction */
    real distance;   /* m: the distance covered in the current stroke */
    real duration;   /* s: the time of the current stroke */
    real correction; /* m/s: added to the command when asking the schedule */
} speed_loop;

static speed_loop loop;

/* Ends a stroke: its mean speed updates the PI correction. The integral stops when the
   schedule speed is clamped at a grid end, so it does not wind up. */
static void end_stroke(speed_loop *l, real v_cmd)
{
    const real mean = l->distance / l->duration;
    const real error = v_cmd - mean;
    const real ask = v_cmd + (real)SPEED_KP * error + l->integral;
    const int saturated = (ask >= (real)TRIANGULAR_SCHEDULE_V_MAX && error > (real)0) ||
                          (ask <= (real)TRIANGULAR_SCHEDULE_V_MIN && error < (real)0);
    /* integrate only near the command: during a transient the error is the plant's
       own lag, which the integral would otherwise store and release as overshoot */
    const int near = error < (real)SPEED_BAND * v_cmd && -error < (real)SPEED_BAND * v_cmd;
    if (!saturated && near) {
        l->integral += (real)SPEED_KI * error * l->duration;
    }
    l->correction = (real)SPEED_KP * error + l->integral;
    l->distance = (real)0;
    l->duration = (real)0;
}

/* Writes `t,v_cmd,v` for tick `k` (t from the tick count, so it is exact). */
static void print_row(long k, real v_cmd, real v)
{
    char line[96] = "";
    const long ms = k * (1000 / CONTROL_RATE_HZ);
    (void)csv_fixed(line, sizeof line, (double)(ms / 1000), 0);
    {
        /* the milliseconds as three digits after the point */
        char frac[8] = ".000";
        long rest = ms % 1000;
        frac[1] = (char)('0' + (int)(rest / 100));
        frac[2] = (char)('0' + (int)(rest / 10 % 10));
        frac[3] = (char)('0' + (int)(rest % 10));
        (void)csv_text(line, sizeof line, frac);
    }
    (void)csv_text(line, sizeof line, ",");
    (void)csv_fixed(line, sizeof line, (double)v_cmd, SPEED_DECIMALS);
    (void)csv_text(line, sizeof line, ",");
    (void)csv_fixed(line, sizeof line, (double)v, SPEED_DECIMALS);
    (void)csv_text(line, sizeof line, "\n");
    board_write(line);
}

int main(void)
{
    const real h = (real)1 / (real)CONTROL_RATE_HZ;
    const long ticks = (long)END_TIME_S * CONTROL_RATE_HZ;
    const long step_tick = (long)STEP_TIME_S * CONTROL_RATE_HZ;
    const long print_every = CONTROL_RATE_HZ / PRINT_RATE_HZ;
    real phase = (real)0;
    long k;
    triangular_plant_init(&plant, (real)0);
    board_write("t,v_cmd,v\n");
    for (k = 0; k <= ticks; ++k) {
        const real v_cmd = (real)(k < step_tick ? V_CMD_BEFORE : V_CMD_AFTER);
        int status;
        if (k % print_every == 0) {
            print_row(k, v_cmd, plant.v);
        }
        if (k == ticks) {
            break;
        }
        {
            /* the plant's input is taken at the middle of the step: the phase advances
               half a step on the first tick and a whole step after that */
            const real before = phase;
            (void)triangular_schedule_eval(v_cmd + loop.correction, k == 0 ? h / (real)2 : h, &phase, u, joint_ref);
            if (phase < before) {
                end_stroke(&loop, v_cmd);
            }
        }
        loop.distance += h * plant.v;
        loop.duration += h;
        status = triangular_plant_step(h, u, &plant, &workspace);
        if (status != TRIANGULAR_PLANT_OK) {
            board_write("error: the plant step failed\n");
            return 1;
        }
    }
    return 0;
}
