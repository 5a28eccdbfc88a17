/* matrix.c - 4x4 column-major double matrices (OpenGL conventions). */

#include <IceT.h>
#include <IceTDevMatrix.h>

#include <math.h>
#include <string.h>

#define M(mat, row, col) ICET_MATRIX(mat, row, col)

void
icetMatrixMultiply(IceTDouble *C, const IceTDouble *A,
                   const IceTDouble *B)
{
    int row, col, k;
    for (col = 0; col < 4; col++) {
        for (row = 0; row < 4; row++) {
            IceTDouble sum = 0.0;
            for (k = 0; k < 4; k++) sum += M(A, row, k) * M(B, k, col);
            M(C, row, col) = sum;
        }
    }
}

void
icetMatrixPostMultiply(IceTDouble *A, const IceTDouble *B)
{
    IceTDouble product[16];
    icetMatrixMultiply(product, A, B);
    icetMatrixCopy(A, product);
}

void
icetMatrixVectorMultiply(IceTDouble *out, const IceTDouble *A,
                         const IceTDouble *v)
{
    IceTDouble result[4];
    int row, k;
    for (row = 0; row < 4; row++) {
        result[row] = 0.0;
        for (k = 0; k < 4; k++) result[row] += M(A, row, k) * v[k];
    }
    /* Through a temporary so out may be v. */
    memcpy(out, result, sizeof(result));
}

void
icetMatrixCopy(IceTDouble *matrix_dest, const IceTDouble *matrix_src)
{
    memmove(matrix_dest, matrix_src, 16 * sizeof(IceTDouble));
}

void
icetMatrixIdentity(IceTDouble *mat_out)
{
    int i;
    for (i = 0; i < 16; i++) mat_out[i] = 0.0;
    for (i = 0; i < 4; i++) M(mat_out, i, i) = 1.0;
}

void
icetMatrixOrtho(IceTDouble left, IceTDouble right,
                IceTDouble bottom, IceTDouble top,
                IceTDouble znear, IceTDouble zfar,
                IceTDouble *mat_out)
{
    icetMatrixIdentity(mat_out);
    M(mat_out, 0, 0) = 2.0 / (right - left);
    M(mat_out, 1, 1) = 2.0 / (top - bottom);
    M(mat_out, 2, 2) = -2.0 / (zfar - znear);
    M(mat_out, 0, 3) = -(right + left) / (right - left);
    M(mat_out, 1, 3) = -(top + bottom) / (top - bottom);
    M(mat_out, 2, 3) = -(zfar + znear) / (zfar - znear);
}

void
icetMatrixFrustum(IceTDouble left, IceTDouble right,
                  IceTDouble bottom, IceTDouble top,
                  IceTDouble znear, IceTDouble zfar,
                  IceTDouble *mat_out)
{
    int i;
    for (i = 0; i < 16; i++) mat_out[i] = 0.0;
    M(mat_out, 0, 0) = 2.0 * znear / (right - left);
    M(mat_out, 1, 1) = 2.0 * znear / (top - bottom);
    M(mat_out, 0, 2) = (right + left) / (right - left);
    M(mat_out, 1, 2) = (top + bottom) / (top - bottom);
    M(mat_out, 2, 2) = -(zfar + znear) / (zfar - znear);
    M(mat_out, 3, 2) = -1.0;
    M(mat_out, 2, 3) = -2.0 * zfar * znear / (zfar - znear);
}

void
icetMatrixScale(IceTDouble x, IceTDouble y, IceTDouble z,
                IceTDouble *mat_out)
{
    icetMatrixIdentity(mat_out);
    M(mat_out, 0, 0) = x;
    M(mat_out, 1, 1) = y;
    M(mat_out, 2, 2) = z;
}

void
icetMatrixTranslate(IceTDouble x, IceTDouble y, IceTDouble z,
                    IceTDouble *mat_out)
{
    icetMatrixIdentity(mat_out);
    M(mat_out, 0, 3) = x;
    M(mat_out, 1, 3) = y;
    M(mat_out, 2, 3) = z;
}

void
icetMatrixRotate(IceTDouble angle, IceTDouble x, IceTDouble y,
                 IceTDouble z, IceTDouble *mat_out)
{
    const IceTDouble radians = angle * (3.14159265358979323846 / 180.0);
    const IceTDouble c = cos(radians);
    const IceTDouble s = sin(radians);
    const IceTDouble t = 1.0 - c;
    IceTDouble length = sqrt(x*x + y*y + z*z);

    icetMatrixIdentity(mat_out);
    /* glRotate leaves a zero axis undefined; identity is the sane reading. */
    if (length == 0.0) return;
    x /= length;
    y /= length;
    z /= length;

    M(mat_out, 0, 0) = x*x*t + c;
    M(mat_out, 0, 1) = x*y*t - z*s;
    M(mat_out, 0, 2) = x*z*t + y*s;
    M(mat_out, 1, 0) = y*x*t + z*s;
    M(mat_out, 1, 1) = y*y*t + c;
    M(mat_out, 1, 2) = y*z*t - x*s;
    M(mat_out, 2, 0) = z*x*t - y*s;
    M(mat_out, 2, 1) = z*y*t + x*s;
    M(mat_out, 2, 2) = z*z*t + c;
}

void
icetMatrixMultiplyScale(IceTDouble *mat_out,
                        IceTDouble x, IceTDouble y, IceTDouble z)
{
    IceTDouble factor[16];
    icetMatrixScale(x, y, z, factor);
    icetMatrixPostMultiply(mat_out, factor);
}

void
icetMatrixMultiplyTranslate(IceTDouble *mat_out,
                            IceTDouble x, IceTDouble y, IceTDouble z)
{
    IceTDouble factor[16];
    icetMatrixTranslate(x, y, z, factor);
    icetMatrixPostMultiply(mat_out, factor);
}

void
icetMatrixMultiplyRotate(IceTDouble *mat_out, IceTDouble angle,
                         IceTDouble x, IceTDouble y, IceTDouble z)
{
    IceTDouble factor[16];
    icetMatrixRotate(angle, x, y, z, factor);
    icetMatrixPostMultiply(mat_out, factor);
}

/* Gauss-Jordan elimination with partial pivoting on [A | I]. */
IceTBoolean
icetMatrixInverse(const IceTDouble *matrix_in,
                  IceTDouble *matrix_out)
{
    IceTDouble a[4][8];
    IceTDouble largest = 0.0;
    int row, col, pivot_col;

    for (row = 0; row < 4; row++) {
        for (col = 0; col < 4; col++) {
            a[row][col] = M(matrix_in, row, col);
            a[row][col + 4] = (row == col) ? 1.0 : 0.0;
            if (fabs(a[row][col]) > largest) largest = fabs(a[row][col]);
        }
    }
    if (!(largest > 0.0) || !isfinite(largest)) return ICET_FALSE;

    for (pivot_col = 0; pivot_col < 4; pivot_col++) {
        int best = pivot_col;
        IceTDouble scale;
        for (row = pivot_col + 1; row < 4; row++) {
            if (fabs(a[row][pivot_col]) > fabs(a[best][pivot_col])) {
                best = row;
            }
        }
        /* Relative threshold: a pivot this small means rank deficiency. */
        if (fabs(a[best][pivot_col]) <= 1e-14 * largest) return ICET_FALSE;
        if (best != pivot_col) {
            for (col = 0; col < 8; col++) {
                IceTDouble swap = a[best][col];
                a[best][col] = a[pivot_col][col];
                a[pivot_col][col] = swap;
            }
        }
        scale = 1.0 / a[pivot_col][pivot_col];
        for (col = 0; col < 8; col++) a[pivot_col][col] *= scale;
        for (row = 0; row < 4; row++) {
            IceTDouble factor = a[row][pivot_col];
            if (row == pivot_col || factor == 0.0) continue;
            for (col = 0; col < 8; col++) {
                a[row][col] -= factor * a[pivot_col][col];
            }
        }
    }

    for (row = 0; row < 4; row++) {
        for (col = 0; col < 4; col++) {
            M(matrix_out, row, col) = a[row][col + 4];
        }
    }
    return ICET_TRUE;
}

void
icetMatrixTranspose(const IceTDouble *matrix_in, IceTDouble *matrix_out)
{
    IceTDouble result[16];
    int row, col;
    for (row = 0; row < 4; row++) {
        for (col = 0; col < 4; col++) {
            M(result, col, row) = M(matrix_in, row, col);
        }
    }
    memcpy(matrix_out, result, sizeof(result));
}

IceTBoolean
icetMatrixInverseTranspose(const IceTDouble *matrix_in,
                           IceTDouble *matrix_out)
{
    IceTDouble inverse[16];
    if (!icetMatrixInverse(matrix_in, inverse)) return ICET_FALSE;
    icetMatrixTranspose(inverse, matrix_out);
    return ICET_TRUE;
}
