/* SPDX-License-Identifier: Apache-2.0 */
/* Archive records, an inline archive read back, and an instanced object. */
#include <ri.h>

int main(int argc, char** argv) {
    RtFloat fov = 50;
    RtObjectHandle ball;
    RtColor blue = {0.1f, 0.2f, 1};
    (void)argc;
    RiBegin(argv[1]);
    RiArchiveRecord(RI_STRUCTURE, "RenderMan RIB-Structure 1.1");
    RiArchiveRecord(RI_COMMENT, " written by the %s compatibility test, %d objects", "librib", 2);
    RiFormat(64, 48, 1);
    RiProjection(RI_PERSPECTIVE, RI_FOV, &fov, RI_NULL);
    RiTranslate(0, 0, 8);
    RiWorldBegin();
    RiLightSource(RI_AMBIENTLIGHT, RI_NULL);
    RiArchiveBegin("bluething", RI_NULL);
    RiColor(blue);
    RiArchiveEnd();
    ball = RiObjectBegin();
    RiSphere(1, -1, 1, 360, RI_NULL);
    RiObjectEnd();
    RiAttributeBegin();
    RiReadArchive("bluething", 0, RI_NULL);
    RiTranslate(-1.5f, 0, 0);
    RiObjectInstance(ball);
    RiAttributeEnd();
    RiAttributeBegin();
    RiTranslate(1.5f, 0, 0);
    RiObjectInstance(ball);
    RiAttributeEnd();
    RiWorldEnd();
    RiEnd();
    return 0;
}
