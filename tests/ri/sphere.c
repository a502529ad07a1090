/* SPDX-License-Identifier: Apache-2.0 */
/* The RenderMan Interface's first example: a lit plastic sphere (written to argv[1]). */
#include <ri.h>

int main(int argc, char** argv) {
    RtFloat fov = 45, intensity = 1.5f, kd = 0.8f;
    RtColor red = {1, 0.2f, 0.1f};
    RtPoint from = {0, 0, -10}, to = {0, 0, 0};
    (void)argc;
    RiBegin(argv[1]);
    RiDisplay("sphere.tif", RI_FILE, RI_RGBA, RI_NULL);
    RiFormat(64, 48, 1);
    RiPixelSamples(2, 2);
    RiPixelFilter(RiGaussianFilter, 2, 2);
    RiProjection(RI_PERSPECTIVE, RI_FOV, &fov, RI_NULL);
    RiTranslate(0, 0, 5);
    RiWorldBegin();
    RiLightSource(RI_AMBIENTLIGHT, RI_INTENSITY, &intensity, RI_NULL);
    RiLightSource(RI_DISTANTLIGHT, RI_INTENSITY, &intensity, RI_FROM, from, RI_TO, to, RI_NULL);
    RiAttributeBegin();
    RiColor(red);
    RiSurface(RI_PLASTIC, RI_KD, &kd, RI_NULL);
    RiSphere(1.5f, -1.5f, 1.5f, 360, RI_NULL);
    RiAttributeEnd();
    RiWorldEnd();
    RiEnd();
    return 0;
}
