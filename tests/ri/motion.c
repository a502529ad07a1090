/* SPDX-License-Identifier: Apache-2.0 */
/* Motion blur: a sphere moving across the frame while the shutter is open. */
#include <ri.h>

int main(int argc, char** argv) {
    RtFloat fov = 40;
    (void)argc;
    RiBegin(argv[1]);
    RiFormat(64, 48, 1);
    RiShutter(0, 1);
    RiProjection(RI_PERSPECTIVE, RI_FOV, &fov, RI_NULL);
    RiTranslate(0, 0, 8);
    RiWorldBegin();
    RiLightSource(RI_AMBIENTLIGHT, RI_NULL);
    RiSurface(RI_MATTE, RI_NULL);
    RiAttributeBegin();
    RiMotionBegin(2, 0.0, 1.0);
    RiTranslate(-1, 0, 0);
    RiTranslate(1, 0, 0);
    RiMotionEnd();
    RiSphere(1, -1, 1, 360, RI_NULL);
    RiAttributeEnd();
    RiWorldEnd();
    RiEnd();
    return 0;
}
