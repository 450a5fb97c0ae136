#include "body/rigidbody.h"

#include <math.h>

void ssQuat_ToDcm(const double qIn[4], double m[3][3])
{
	double inv = 1.0 / sqrt(qIn[0] * qIn[0] + qIn[1] * qIn[1] + qIn[2] * qIn[2] + qIn[3] * qIn[3]);
	double q[4] = {qIn[0] * inv, qIn[1] * inv, qIn[2] * inv, qIn[3] * inv};
	ssQuat_ToDcmUnit(q, m);
}


void ssQuat_FromEuler(const double e[3], double q[4])
{
	double cf = cos(0.5 * e[0]), sf = sin(0.5 * e[0]);
	double ct = cos(0.5 * e[1]), st = sin(0.5 * e[1]);
	double cp = cos(0.5 * e[2]), sp = sin(0.5 * e[2]);
	q[0] = cf * ct * cp + sf * st * sp;
	q[1] = sf * ct * cp - cf * st * sp;
	q[2] = cf * st * cp + sf * ct * sp;
	q[3] = cf * ct * sp - sf * st * cp;
}

void ssDcm_ToEuler(const double m[3][3], double e[3])
{
	double s = -m[2][0];
	if (s > 1) s = 1;
	if (s < -1) s = -1;
	e[0] = atan2(m[2][1], m[2][2]);
	e[1] = asin(s);
	e[2] = atan2(m[1][0], m[0][0]);
	/* atan2 gives -pi for a negative zero; the documented range is (-pi, pi] */
	for (int k = 0; k < 3; k += 2)
		if (e[k] <= -3.14159265358979323846) e[k] = 3.14159265358979323846;
}



int ssMat3_InverseSym(const double A[3][3], double inv[3][3])
{
	double c00 = A[1][1] * A[2][2] - A[1][2] * A[2][1];
	double c01 = A[1][2] * A[2][0] - A[1][0] * A[2][2];
	double c02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
	double det = A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02;
	if (!(fabs(det) > 0) || !isfinite(det)) return -1;
	double r = 1.0 / det;
	inv[0][0] = c00 * r;
	inv[1][0] = c01 * r;
	inv[2][0] = c02 * r;
	inv[0][1] = (A[0][2] * A[2][1] - A[0][1] * A[2][2]) * r;
	inv[1][1] = (A[0][0] * A[2][2] - A[0][2] * A[2][0]) * r;
	inv[2][1] = (A[0][1] * A[2][0] - A[0][0] * A[2][1]) * r;
	inv[0][2] = (A[0][1] * A[1][2] - A[0][2] * A[1][1]) * r;
	inv[1][2] = (A[0][2] * A[1][0] - A[0][0] * A[1][2]) * r;
	inv[2][2] = (A[0][0] * A[1][1] - A[0][1] * A[1][0]) * r;
	return 0;
}
