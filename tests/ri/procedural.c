/* SPDX-License-Identifier: Apache-2.0 */
/* A delayed-read-archive procedural: writes the archive (argv[2]) with one context, then the
 * scene (argv[1]) that references it by the name argv[3]. */
#include <ri.h>
#include <stdlib.h>

static int g_freed = 0;
static RtVoid freeData(RtPointer data) {
    (void)data;
    ++g_freed;
}

int main(int argc, char** argv) {
    RtFloat fov = 50;
    RtBound bound = {-1, 1, -1, 1, -1, 1};
    RtString data[1];
    (void)argc;
    RiBegin(argv[2]);
    RiAttributeBegin();
    RiSphere(1, -1, 1, 360, RI_NULL);
    RiAttributeEnd();
    RiEnd();

    RiBegin(argv[1]);
    RiFormat(64, 48, 1);
    RiProjection(RI_PERSPECTIVE, RI_FOV, &fov, RI_NULL);
    RiTranslate(0, 0, 6);
    RiWorldBegin();
    RiLightSource(RI_AMBIENTLIGHT, RI_NULL);
    data[0] = argv[3];
    RiProcedural((RtPointer)data, bound, RiProcDelayedReadArchive, freeData);
    RiWorldEnd();
    RiEnd();
    return g_freed == 1 ? 0 : 3;
}
