/* IceTDevMatrix.h - 4x4 double matrices, column-major as in OpenGL. */

#ifndef ICET_DEV_MATRIX_H
#define ICET_DEV_MATRIX_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Element (row, column) of a column-major 4x4 matrix. */
#define ICET_MATRIX(matrix, row, column) ((matrix)[(column)*4 + (row)])

/* C = A*B.  C must not alias A or B. */
ICET_EXPORT void icetMatrixMultiply(IceTDouble *C,
                                    const IceTDouble *A,
                                    const IceTDouble *B);
/* A = A*B. */
ICET_EXPORT void icetMatrixPostMultiply(IceTDouble *A, const IceTDouble *B);
/* out = A*v for a 4-vector v. */
ICET_EXPORT void icetMatrixVectorMultiply(IceTDouble *out,
                                          const IceTDouble *A,
                                          const IceTDouble *v);
ICET_EXPORT void icetMatrixCopy(IceTDouble *matrix_dest,
                                const IceTDouble *matrix_src);

/* Builders: the same matrices as glLoadIdentity, glOrtho, glFrustum,
 * glScale, glTranslate and glRotate (angle in degrees). */
ICET_EXPORT void icetMatrixIdentity(IceTDouble *mat_out);
ICET_EXPORT void icetMatrixOrtho(IceTDouble left, IceTDouble right,
                                 IceTDouble bottom, IceTDouble top,
                                 IceTDouble znear, IceTDouble zfar,
                                 IceTDouble *mat_out);
ICET_EXPORT void icetMatrixFrustum(IceTDouble left, IceTDouble right,
                                   IceTDouble bottom, IceTDouble top,
                                   IceTDouble znear, IceTDouble zfar,
                                   IceTDouble *mat_out);
ICET_EXPORT void icetMatrixScale(IceTDouble x, IceTDouble y, IceTDouble z,
                                 IceTDouble *mat_out);
ICET_EXPORT void icetMatrixTranslate(IceTDouble x, IceTDouble y, IceTDouble z,
                                     IceTDouble *mat_out);
ICET_EXPORT void icetMatrixRotate(IceTDouble angle,
                                  IceTDouble x, IceTDouble y, IceTDouble z,
                                  IceTDouble *mat_out);

/* mat_out = mat_out * (scale | translate | rotate). */
ICET_EXPORT void icetMatrixMultiplyScale(IceTDouble *mat_out,
                                         IceTDouble x, IceTDouble y,
                                         IceTDouble z);
ICET_EXPORT void icetMatrixMultiplyTranslate(IceTDouble *mat_out,
                                             IceTDouble x, IceTDouble y,
                                             IceTDouble z);
ICET_EXPORT void icetMatrixMultiplyRotate(IceTDouble *mat_out,
                                          IceTDouble angle,
                                          IceTDouble x, IceTDouble y,
                                          IceTDouble z);

/* Return ICET_FALSE (and leave the output undefined) for a singular matrix. */
ICET_EXPORT IceTBoolean icetMatrixInverse(const IceTDouble *matrix_in,
                                          IceTDouble *matrix_out);
ICET_EXPORT void icetMatrixTranspose(const IceTDouble *matrix_in,
                                     IceTDouble *matrix_out);
ICET_EXPORT IceTBoolean icetMatrixInverseTranspose(const IceTDouble *matrix_in,
                                                   IceTDouble *matrix_out);

#define icetDot3(v1, v2) \
    ((v1)[0]*(v2)[0] + (v1)[1]*(v2)[1] + (v1)[2]*(v2)[2])
#define icetDot4(v1, v2) \
    ((v1)[0]*(v2)[0] + (v1)[1]*(v2)[1] + (v1)[2]*(v2)[2] + (v1)[3]*(v2)[3])

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_MATRIX_H */
