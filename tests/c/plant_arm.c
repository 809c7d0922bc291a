/* The smallest program that steps the triangular plant, for arm-none-eabi-size
   (tests/plant_c.rs): init, then steps with a constant input until a step fails. */
#include "triangular_plant.h"

typedef triangular_plant_real real;

int main(void)
{
    static triangular_plant_state s;
    static triangular_plant_workspace w;
    static real u[TRIANGULAR_PLANT_NU];
    int k, status = TRIANGULAR_PLANT_OK;
    triangular_plant_init(&s, (real)0.4);
    for (k = 0; k < 100 && status == TRIANGULAR_PLANT_OK; ++k) {
        u[k % TRIANGULAR_PLANT_NU] = (real)1e-3;
        status = triangular_plant_step((real)0.005, u, &s, &w);
    }
    return status;
}
