/* ranks: 1 2 */
/* t_matrix.c - 4x4 column-major matrices: products, the GL-style
 * builders against hand-computed entries, inverses and transposes. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevMatrix.h>

#include <math.h>

static int matrix_near(const IceTDouble *actual, const IceTDouble *expected,
                       double tolerance, const char *what)
{
    int i;
    for (i = 0; i < 16; i++) {
        if (!(fabs(actual[i] - expected[i]) <= tolerance)) {
            return TH_CHECK(0, "%s: element %d (row %d, col %d) = %.17g, "
                            "expected %.17g", what, i, i % 4, i / 4,
                            actual[i], expected[i]);
        }
    }
    return 1;
}

static void products(void)
{
    IceTDouble a[16], b[16], c[16], v[4] = { 1, -2, 3, -4 }, out[4];
    /* a[i] = i+1, b[i] = (7i mod 5) - 2; c = a*b worked out by hand. */
    static const IceTDouble expected[16] = {
        3, 2, 1, 0, 17, 18, 19, 20, -14, -16, -18, -20, -20, -20, -20, -20
    };
    int i;

    for (i = 0; i < 16; i++) {
        a[i] = i + 1;
        b[i] = (7 * i) % 5 - 2;
    }

    th_config("matrix: column-major product and post-multiply");
    icetMatrixMultiply(c, a, b);
    matrix_near(c, expected, 0.0, "a*b");
    icetMatrixPostMultiply(a, b);
    matrix_near(a, expected, 0.0, "a *= b");
    th_config_end();

    th_config("matrix: matrix times vector, in place too");
    for (i = 0; i < 16; i++) a[i] = i + 1;
    icetMatrixVectorMultiply(out, a, v);
    TH_CHECK(out[0] == -34 && out[1] == -36 && out[2] == -38
             && out[3] == -40, "a*v = %g %g %g %g", out[0], out[1], out[2],
             out[3]);
    icetMatrixVectorMultiply(v, a, v);
    TH_CHECK(v[0] == -34 && v[3] == -40, "in place a*v wrong");
    th_config_end();

    th_config("matrix: ICET_MATRIX, copy, identity, transpose, dot");
    TH_CHECK(ICET_MATRIX(a, 1, 2) == 10 && ICET_MATRIX(a, 3, 0) == 4,
             "ICET_MATRIX is not column-major");
    icetMatrixCopy(c, a);
    matrix_near(c, a, 0.0, "copy");
    icetMatrixTranspose(a, b);
    TH_CHECK(ICET_MATRIX(b, 2, 1) == 10 && b[1] == 5 && b[4] == 2,
             "transpose wrong");
    icetMatrixTranspose(b, b);
    matrix_near(b, a, 0.0, "transpose twice, in place");
    icetMatrixIdentity(c);
    icetMatrixMultiply(b, a, c);
    matrix_near(b, a, 0.0, "a*I");
    TH_CHECK(icetDot3(a, a + 4) == 1*5 + 2*6 + 3*7
             && icetDot4(a, a + 4) == 1*5 + 2*6 + 3*7 + 4*8, "dot");
    th_config_end();
}

static void builders(void)
{
    IceTDouble m[16], p[4], q[4];
    /* glOrtho(-1, 3, -2, 2, 1, 5): 2/4, 2/4, -2/4; -(3-1)/4, 0, -(5+1)/4 */
    static const IceTDouble ortho[16] = {
        0.5, 0, 0, 0,   0, 0.5, 0, 0,   0, 0, -0.5, 0,   -0.5, 0, -1.5, 1
    };
    /* glFrustum(0, 2, -1, 3, 2, 10): 2n/(r-l)=2, 2n/(t-b)=1,
     * (r+l)/(r-l)=1, (t+b)/(t-b)=0.5, -(f+n)/(f-n)=-1.5, -2fn/(f-n)=-5 */
    static const IceTDouble frustum[16] = {
        2, 0, 0, 0,   0, 1, 0, 0,   1, 0.5, -1.5, -1,   0, 0, -5, 0
    };
    static const IceTDouble scale[16] = {
        2, 0, 0, 0,   0, 3, 0, 0,   0, 0, 4, 0,   0, 0, 0, 1
    };
    static const IceTDouble translate[16] = {
        1, 0, 0, 0,   0, 1, 0, 0,   0, 0, 1, 0,   5, -6, 7, 1
    };
    /* 90 degrees about +z: x -> y, y -> -x. */
    static const IceTDouble rotate_z90[16] = {
        0, 1, 0, 0,   -1, 0, 0, 0,   0, 0, 1, 0,   0, 0, 0, 1
    };
    /* 120 degrees about (1,1,1): x -> y -> z -> x. */
    static const IceTDouble rotate_diag120[16] = {
        0, 1, 0, 0,   0, 0, 1, 0,   1, 0, 0, 0,   0, 0, 0, 1
    };
    /* 180 degrees about x. */
    static const IceTDouble rotate_x180[16] = {
        1, 0, 0, 0,   0, -1, 0, 0,   0, 0, -1, 0,   0, 0, 0, 1
    };

    th_config("matrix: ortho and frustum as glOrtho / glFrustum");
    icetMatrixOrtho(-1, 3, -2, 2, 1, 5, m);
    matrix_near(m, ortho, 1e-15, "ortho");
    icetMatrixFrustum(0, 2, -1, 3, 2, 10, m);
    matrix_near(m, frustum, 1e-15, "frustum");
    /* A point on the near plane's corner maps to NDC (-1,-1,-1). */
    p[0] = 0; p[1] = -1; p[2] = -2; p[3] = 1;
    icetMatrixVectorMultiply(q, m, p);
    TH_CHECK(fabs(q[0] / q[3] + 1) < 1e-15 && fabs(q[1] / q[3] + 1) < 1e-15
             && fabs(q[2] / q[3] + 1) < 1e-15, "near corner -> %g %g %g",
             q[0] / q[3], q[1] / q[3], q[2] / q[3]);
    th_config_end();

    th_config("matrix: scale, translate and rotate as glScale/...");
    icetMatrixScale(2, 3, 4, m);
    matrix_near(m, scale, 0.0, "scale");
    icetMatrixTranslate(5, -6, 7, m);
    matrix_near(m, translate, 0.0, "translate");
    icetMatrixRotate(90, 0, 0, 1, m);
    matrix_near(m, rotate_z90, 1e-15, "rotate 90 about z");
    icetMatrixRotate(90, 0, 0, 2.5, m);
    matrix_near(m, rotate_z90, 1e-15, "rotate 90 about unnormalized z");
    icetMatrixRotate(120, 1, 1, 1, m);
    matrix_near(m, rotate_diag120, 1e-15, "rotate 120 about (1,1,1)");
    icetMatrixRotate(180, 1, 0, 0, m);
    matrix_near(m, rotate_x180, 1e-15, "rotate 180 about x");
    icetMatrixRotate(-90, 0, 0, 1, m);
    TH_CHECK(fabs(ICET_MATRIX(m, 0, 1) - 1) < 1e-15
             && fabs(ICET_MATRIX(m, 1, 0) + 1) < 1e-15, "rotate -90");
    th_config_end();

    th_config("matrix: icetMatrixMultiply* post-multiply in place");
    icetMatrixScale(2, 2, 2, m);
    icetMatrixMultiplyTranslate(m, 1, 0, 0);
    /* scale * translate: the translation is scaled too. */
    TH_CHECK(ICET_MATRIX(m, 0, 3) == 2 && ICET_MATRIX(m, 0, 0) == 2,
             "scale*translate wrong");
    icetMatrixTranslate(1, 0, 0, m);
    icetMatrixMultiplyScale(m, 2, 3, 4);
    TH_CHECK(ICET_MATRIX(m, 0, 3) == 1 && ICET_MATRIX(m, 1, 1) == 3
             && ICET_MATRIX(m, 2, 2) == 4, "translate*scale wrong");
    icetMatrixIdentity(m);
    icetMatrixMultiplyRotate(m, 90, 0, 0, 1);
    icetMatrixMultiplyTranslate(m, 1, 0, 0);
    /* Rotate after translating: (0,0,0) -> (1,0,0) -> (0,1,0). */
    TH_CHECK(fabs(ICET_MATRIX(m, 0, 3)) < 1e-15
             && fabs(ICET_MATRIX(m, 1, 3) - 1) < 1e-15, "rotate*translate");
    th_config_end();
}

static void inverses(void)
{
    IceTDouble a[16], inv[16], product[16], identity[16], expected[16];
    th_rng rng;
    int trial, i, ok = 1;

    icetMatrixIdentity(identity);

    th_config("matrix: inverse of 200 random well-conditioned matrices");
    th_rng_seed(&rng, 4711);
    for (trial = 0; trial < 200 && ok; trial++) {
        for (i = 0; i < 16; i++) a[i] = 2.0 * th_rng_unit(&rng) - 1.0;
        /* Diagonally dominant, so the condition number stays small. */
        for (i = 0; i < 4; i++) ICET_MATRIX(a, i, i) += 4.0;
        ok &= TH_CHECK(icetMatrixInverse(a, inv), "trial %d singular", trial);
        icetMatrixMultiply(product, inv, a);
        ok &= matrix_near(product, identity, 1e-12, "inverse*a");
        icetMatrixMultiply(product, a, inv);
        ok &= matrix_near(product, identity, 1e-12, "a*inverse");
    }
    th_config_end();

    th_config("matrix: inverse needs pivoting (zero leading entry)");
    for (i = 0; i < 16; i++) a[i] = 0;
    ICET_MATRIX(a, 0, 1) = 2; ICET_MATRIX(a, 1, 0) = 4;
    ICET_MATRIX(a, 2, 3) = 1; ICET_MATRIX(a, 3, 2) = -8;
    TH_CHECK(icetMatrixInverse(a, inv), "permutation reported singular");
    for (i = 0; i < 16; i++) expected[i] = 0;
    ICET_MATRIX(expected, 1, 0) = 0.5; ICET_MATRIX(expected, 0, 1) = 0.25;
    ICET_MATRIX(expected, 3, 2) = 1; ICET_MATRIX(expected, 2, 3) = -0.125;
    matrix_near(inv, expected, 1e-15, "inverse of scaled permutation");
    th_config_end();

    th_config("matrix: known inverses, in place too");
    icetMatrixTranslate(1, 2, 3, a);
    TH_CHECK(icetMatrixInverse(a, a), "translate singular");
    icetMatrixTranslate(-1, -2, -3, expected);
    matrix_near(a, expected, 0.0, "inverse translate");
    icetMatrixScale(2, 4, 8, a);
    TH_CHECK(icetMatrixInverseTranspose(a, inv), "scale singular");
    icetMatrixScale(0.5, 0.25, 0.125, expected);
    matrix_near(inv, expected, 0.0, "inverse transpose of scale");
    icetMatrixTranslate(1, 2, 3, a);
    TH_CHECK(icetMatrixInverseTranspose(a, inv), "translate singular");
    TH_CHECK(ICET_MATRIX(inv, 3, 0) == -1 && ICET_MATRIX(inv, 3, 2) == -3
             && ICET_MATRIX(inv, 0, 3) == 0, "inverse transpose layout");
    th_config_end();

    th_config("matrix: singular matrices give ICET_FALSE");
    for (i = 0; i < 16; i++) a[i] = 0;
    TH_CHECK(!icetMatrixInverse(a, inv), "zero matrix inverted");
    for (i = 0; i < 16; i++) a[i] = i + 1; /* rank 2 */
    TH_CHECK(!icetMatrixInverse(a, inv), "rank-2 matrix inverted");
    icetMatrixScale(1, 1, 0, a);
    TH_CHECK(!icetMatrixInverse(a, inv), "flattening scale inverted");
    TH_CHECK(!icetMatrixInverseTranspose(a, inv), "inverse transpose");
    th_config_end();
}

int t_matrix(void)
{
    products();
    builders();
    inverses();
    return 0;
}
