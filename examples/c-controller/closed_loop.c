/*
 * A speed controller end to end, in C only: the speed-scheduled gait of the
 * `triangular` model drives its reduced-order plant.
 *
 * Every control tick (CONTROL_RATE_HZ) the schedule turns the commanded speed and the
 * phase it keeps into the actuator torques u, and the plant (the reduced equations of
 * motion, with the forward speed as a state) advances one implicit-midpoint step under
 * them. The command is 0.2 m/s, steps to 0.4 m/s at t = 30 s, and the run ends at
 * t = 60 s; at PRINT_RATE_HZ the example prints one CSV line `t,v_cmd,v` (s, m/s, m/s).
 *
 * The plant stands in for the robot: on a real board the same loop would send u (or the
 * joint references the schedule also gives) to the actuators and read the speed back.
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
#define PRINT_RATE_HZ 10
#define STEP_TIME_S 30
#define END_TIME_S 60
#define V_CMD_BEFORE 0.2
#define V_CMD_AFTER 0.4
/* digits after the point of the printed speeds */
#define SPEED_DECIMALS 6

static triangular_plant_state plant;
static triangular_plant_workspace workspace;
static real u[TRIANGULAR_SCHEDULE_NU];
static real joint_ref[TRIANGULAR_SCHEDULE_NJ];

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
        /* the plant's input is taken at the middle of the step: the phase advances half
           a step on the first tick and a whole step after that */
        (void)triangular_schedule_eval(v_cmd, k == 0 ? h / (real)2 : h, &phase, u, joint_ref);
        status = triangular_plant_step(h, u, &plant, &workspace);
        if (status != TRIANGULAR_PLANT_OK) {
            board_write("error: the plant step failed\n");
            return 1;
        }
    }
    return 0;
}
