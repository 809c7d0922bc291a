/*
 * The embedded use of a generated model header, end to end: a controller loop that
 * plays a periodic gait on the actuators of the `triangular` model.
 *
 * At a fixed control rate it prints, per tick, the time and every actuator torque
 *   u_j(t) = triangular_gait_amplitude[j] * cos(TRIANGULAR_GAIT_OMEGA * t + 2 pi triangular_gait_phase[j])   (N m)
 * as one CSV line. The model header gives the sizes and the actuator table (which
 * joint, which mass each input drives); the gait table gives the frequency, the
 * amplitudes and the phases.
 *
 * Usage: ./controller [TICKS]   (default: one gait period)
 */
#include <stdio.h>
#include <stdlib.h>

#include "triangular.h"
#include "gait_table.h"

/* The gait must be made for this model: a compile-time size check. */
typedef char gait_matches_model[(TRIANGULAR_GAIT_N == TRIANGULAR_N_INPUTS) ? 1 : -1];

#define CONTROL_RATE_HZ 200.0
#define TWO_PI 6.283185307179586

int main(int argc, char **argv)
{
    const double dt = 1.0 / CONTROL_RATE_HZ;
    long ticks = (long)(TWO_PI / TRIANGULAR_GAIT_OMEGA / dt + 0.5);
    long k;
    int j;
    if (argc > 1) {
        char *end = NULL;
        ticks = strtol(argv[1], &end, 10);
        if (end == argv[1] || *end != '\0' || ticks < 0) {
            fprintf(stderr, "usage: %s [TICKS]  (TICKS: a non-negative integer)\n", argv[0]);
            return 2;
        }
    }
    /* header line: which joint (and mass) each input u_j acts on */
    printf("t");
    for (j = 0; j < TRIANGULAR_N_INPUTS; ++j) {
        const triangular_joint *joint = &triangular_joints[triangular_actuators[j]];
        printf(",u%d_joint%d_mass%d", j, triangular_actuators[j], joint->mass);
    }
    printf("\n");
    for (k = 0; k < ticks; ++k) {
        const double t = (double)k * dt;
        printf("%.4f", t);
        for (j = 0; j < TRIANGULAR_N_INPUTS; ++j) {
            const double u = triangular_gait_amplitude[j] * cos(TRIANGULAR_GAIT_OMEGA * t + TWO_PI * triangular_gait_phase[j]);
            printf(",%.6e", u);
        }
        printf("\n");
    }
    return 0;
}
