/* SPDX-License-Identifier: Apache-2.0 */
/* Bad use of the binding: every mistake reaches the error handler, one line each on stdout
 * ("code severity message"); nothing crashes. argv[1] is the output. */
#include <ri.h>
#include <stdio.h>

static RtVoid record(RtInt code, RtInt severity, RtString message) {
    printf("%d %d %s\n", code, severity, message);
}

int main(int argc, char** argv) {
    RtFloat one = 1;
    RtFloat pts[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    RtToken tokens[2];
    RtPointer values[2];
    (void)argc;
    RiErrorHandler(record);
    RiSphere(1, -1, 1, 360, RI_NULL);                         /* before RiBegin */
    RiBegin(argv[1]);
    RiFormat(64, 48, 1);
    RiSphere(1, -1, 1, 360, RI_NULL);                         /* outside World */
    RiWorldBegin();
    RiFormat(10, 10, 1);                                      /* an option inside World */
    RiSurface(0, RI_NULL);                                    /* NULL where a string is due */
    RiSurface(RI_PLASTIC, RI_KD, 0, RI_NULL);                 /* NULL values */
    RiSurface(RI_PLASTIC, "bogus", &one, RI_NULL);            /* undeclared */
    tokens[0] = RI_KD;
    values[0] = &one;
    tokens[1] = (RtToken)(size_t)16;                          /* what a missing RI_NULL reads */
    values[1] = &one;
    RiSurfaceV(RI_PLASTIC, 2, tokens, values);
    RiPolygon(-3, RI_P, pts, RI_NULL);                         /* a negative count */
    RiPolygon(3, "vertex point[] Q", pts, RI_NULL);              /* no count for type[] */
    RiIlluminate(0, 1);                                       /* not a light handle */
    RiPixelFilter((RtFilterFunc)0, 1, 1);                     /* a filter RIB cannot name */
    RiPolygon(3, RI_P, pts, RI_NULL);                          /* valid: written */
    RiWorldEnd();
    RiEnd();
    RiEnd();                                                  /* a second RiEnd */
    RiErrorHandler(RiErrorIgnore);
    RiWorldBegin();                                           /* ignored: nothing printed */
    return 0;
}
