/* SPDX-License-Identifier: Apache-2.0 */
/* A cube as one PointsPolygons mesh with RI_P and RI_N, and declared parameters. */
#include <ri.h>

int main(int argc, char** argv) {
    RtPoint P[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                    {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    RtNormal N[8];
    RtInt nverts[6] = {4, 4, 4, 4, 4, 4};
    RtInt verts[24] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    RtFloat faceShade[6] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
    RtFloat fov = 40, roughness = 0.2f;
    RtToken shade;
    RtToken tokens[3];
    RtPointer values[3];
    int i, k;
    (void)argc;
    for (i = 0; i < 8; ++i)
        for (k = 0; k < 3; ++k) N[i][k] = P[i][k] * 0.57735026f;
    RiBegin(argv[1]);
    RiFormat(64, 48, 1);
    RiProjection(RI_PERSPECTIVE, RI_FOV, &fov, RI_NULL);
    RiTranslate(0, 0, 7);
    RiRotate(30, 1, 1, 0);
    shade = RiDeclare("faceShade", "uniform float");
    RiWorldBegin();
    RiLightSource(RI_AMBIENTLIGHT, RI_NULL);
    RiSurface(RI_PLASTIC, RI_ROUGHNESS, &roughness, RI_NULL);
    tokens[0] = RI_P;
    values[0] = (RtPointer)P;
    tokens[1] = RI_N;
    values[1] = (RtPointer)N;
    tokens[2] = shade;
    values[2] = (RtPointer)faceShade;
    RiPointsPolygonsV(6, nverts, verts, 3, tokens, values);
    RiWorldEnd();
    RiEnd();
    return 0;
}
