/* Drives <model>_plant.h with u(t) = ramp(t) Re[z e^{j w t}] at each step's midpoint (the
   input of wing_runtime::simulate::Drive) and prints v and th at the end of every period,
   for tests/plant_c.rs. drive.h (written by the test) gives H (step, s), STEPS (per
   period), PERIODS, OMEGA (rad/s), RAMP_LEN (s), V0 (m/s), ZRE[] and ZIM[] (N m). */
#include <math.h>
#include <stdio.h>
#include "triangular_plant.h"
#include "drive.h"

typedef triangular_plant_real real;

int main(void)
{
    static triangular_plant_state s;
    static triangular_plant_workspace w;
    real u[TRIANGULAR_PLANT_NU];
    long step;
    int j, status;
    triangular_plant_init(&s, (real)V0);
    for (step = 0; step < (long)STEPS * PERIODS; ++step) {
        const double t = ((double)step + 0.5) * H;
        double f = 1.0;
        if (t < RAMP_LEN) {
            const double x = t / RAMP_LEN;
            f = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
        }
        for (j = 0; j < TRIANGULAR_PLANT_NU; ++j) {
            u[j] = (real)(f * (ZRE[j] * cos(OMEGA * t) - ZIM[j] * sin(OMEGA * t)));
        }
        status = triangular_plant_step((real)H, u, &s, &w);
        if (status != TRIANGULAR_PLANT_OK) {
            printf("status %d at step %ld\n", status, step);
            return 1;
        }
        if ((step + 1) % STEPS == 0) {
            printf("%.17g", (double)s.v);
            for (j = 0; j < TRIANGULAR_PLANT_R; ++j) {
                printf(" %.17g", (double)s.theta[j]);
            }
            printf("\n");
        }
    }
    return 0;
}
