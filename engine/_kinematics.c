/* The robots' kinematics of World.move_robots (engine/world.py), natively.

   It does, operation for operation, what World's own code does (a ** 2 as CPython's float
   power does it, the C library's pow of |a|; the distance moved with Python's own math.hypot,
   which is not the C library's), so the two give the same bits; tests/engine/test_physics.py
   compares them. When an input is not a finite float it changes nothing and returns False,
   and World runs its own code. Inputs without the interface it takes (the lists, the Motion
   tuple of constants) are left to World too, or, after set_strict(True)
   (TEAMPLAY_NATIVE_STRICT=1), are an error.

   Built as an optional extension: without a C compiler World always runs its own. */

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#include "_strict.h"

static inline int
get_float(PyObject *o, double *out)
{
    if (!PyFloat_CheckExact(o))
        return 0;
    *out = PyFloat_AS_DOUBLE(o);
    return isfinite(*out);
}

static PyObject *math_hypot; /* Python's own hypot, which is not the C library's */

/* inputs without the interface: World's own code takes them, or, when strict, an error */
static PyObject *
decline(void)
{
    if (strict) {
        PyErr_SetString(PyExc_RuntimeError,
                        "teamplay native kinematics declined its inputs: they do not have the "
                        "interface it takes (TEAMPLAY_NATIVE_STRICT is set)");
        return NULL;
    }
    Py_RETURN_FALSE;
}

#define MAX_ROBOTS 64

static inline int
list_floats(PyObject *list, Py_ssize_t count, double *out)
{
    if (!PyList_CheckExact(list) || PyList_GET_SIZE(list) < count)
        return 0;
    for (Py_ssize_t i = 0; i < count; i++)
        if (!get_float(PyList_GET_ITEM(list, i), &out[i]))
            return 0;
    return 1;
}

static inline int
set_float(PyObject *list, Py_ssize_t i, double value)
{
    PyObject *f = PyFloat_FromDouble(value);
    if (f == NULL)
        return -1;
    PyList_SetItem(list, i, f); /* steals f */
    return 0;
}

/* move_robots(xs, ys, hs, moved, velocity, headings, speeds, constants): World.move_robots,
   natively. Returns True when it moved the robots, False
   (having changed nothing) when an input is not what it handles: then World runs its own. */
static PyObject *
k_move_robots(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 8)
        return decline();
    PyObject *xs = args[0], *ys = args[1], *hs = args[2], *moved = args[3];
    PyObject *velocity = args[4], *constants = args[7];
    /* the interface: lists of the world's state, and the Motion named tuple of constants */
    if (!PyList_CheckExact(xs) || !PyList_CheckExact(ys) || !PyList_CheckExact(hs) ||
        !PyList_CheckExact(velocity) || !PyList_CheckExact(moved) ||
        !PyList_CheckExact(args[5]) || !PyList_CheckExact(args[6]) || !PyTuple_Check(constants) ||
        PyTuple_GET_SIZE(constants) != 10)
        return decline();
    Py_ssize_t count = PyList_GET_SIZE(xs);
    double x[MAX_ROBOTS], y[MAX_ROBOTS], h[MAX_ROBOTS], want[MAX_ROBOTS], speed[MAX_ROBOTS];
    double c[10];
    if (count > MAX_ROBOTS || PyList_GET_SIZE(moved) < count ||
        PyList_GET_SIZE(velocity) < count)
        return decline();
    for (int k = 0; k < 10; k++)
        if (!PyFloat_CheckExact(PyTuple_GET_ITEM(constants, k)))
            return decline();
    /* the values: finite floats, or World's own code runs */
    if (!list_floats(xs, count, x) || !list_floats(ys, count, y) || !list_floats(hs, count, h) ||
        !list_floats(args[5], count, want) || !list_floats(args[6], count, speed))
        Py_RETURN_FALSE;
    for (int k = 0; k < 10; k++)
        if (!get_float(PyTuple_GET_ITEM(constants, k), &c[k]))
            Py_RETURN_FALSE;
    for (Py_ssize_t i = 0; i < count; i++) {
        PyObject *v = PyList_GET_ITEM(velocity, i);
        double vx, vy;
        if (!PyTuple_CheckExact(v) || PyTuple_GET_SIZE(v) != 2)
            return decline();
        if (!get_float(PyTuple_GET_ITEM(v, 0), &vx) || !get_float(PyTuple_GET_ITEM(v, 1), &vy))
            Py_RETURN_FALSE;
    }
    const double dt = c[0], max_turn = c[1], step_length = c[2], x_limit = c[3], y_limit = c[4];
    const double min_gap2 = c[5], corner_gap2 = c[6], corner_x = c[7], corner_y = c[8];
    const double window = c[9], pi = Py_MATH_PI, two_pi = 2 * Py_MATH_PI;
    /* (a ** 2 in Python is the C library's pow of |a|: float_pow) */
    for (Py_ssize_t i = 0; i < count; i++) {
        double h0 = h[i];
        double turn = fmod(want[i] - h0 + pi, two_pi); /* wrap the turn to (-pi, pi] */
        if (turn <= 0.0)
            turn += two_pi;
        turn -= pi;
        if (turn > max_turn)
            turn = max_turn;
        else if (turn < -max_turn)
            turn = -max_turn;
        double hi = h0 + turn;
        if (hi > pi)
            hi -= two_pi;
        else if (hi <= -pi)
            hi += two_pi;
        h[i] = hi;
        if (set_float(hs, i, hi) < 0)
            return NULL;
        double x0 = x[i], y0 = y[i], nx = 0.0, ny = 0.0;
        double length = speed[i] * step_length;
        int blocked = length == 0.0;
        if (!blocked) {
            nx = x0 + length * cos(hi);
            ny = y0 + length * sin(hi);
            if (nx > x_limit)
                nx = x_limit;
            else if (nx < -x_limit)
                nx = -x_limit;
            if (ny > y_limit)
                ny = y_limit;
            else if (ny < -y_limit)
                ny = -y_limit;
            blocked = pow(fabs(fabs(nx) - corner_x), 2.0) + pow(fabs(fabs(ny) - corner_y), 2.0) <
                      corner_gap2;
            if (!blocked) {
                for (Py_ssize_t j = 0; j < count; j++) {
                    double dx = nx - x[j];
                    if (-window < dx && dx < window && j != i &&
                        dx * dx + pow(fabs(ny - y[j]), 2.0) < min_gap2) {
                        blocked = 1;
                        break;
                    }
                }
            }
        }
        double vx = 0.0, vy = 0.0;
        PyObject *old = PyList_GET_ITEM(velocity, i);
        double ox = PyFloat_AS_DOUBLE(PyTuple_GET_ITEM(old, 0));
        double oy = PyFloat_AS_DOUBLE(PyTuple_GET_ITEM(old, 1));
        if (blocked) {
            if (set_float(moved, i, 0.0) < 0)
                return NULL;
        }
        else {
            x[i] = nx;
            y[i] = ny;
            if (set_float(xs, i, nx) < 0 || set_float(ys, i, ny) < 0)
                return NULL;
            PyObject *dx = PyFloat_FromDouble(nx - x0), *dy = PyFloat_FromDouble(ny - y0);
            PyObject *pair[2] = {dx, dy};
            PyObject *length_moved =
                dx && dy ? PyObject_Vectorcall(math_hypot, pair, 2, NULL) : NULL;
            Py_XDECREF(dx);
            Py_XDECREF(dy);
            if (length_moved == NULL)
                return NULL;
            double travelled = PyFloat_AsDouble(length_moved);
            Py_DECREF(length_moved);
            if (set_float(moved, i, travelled / dt) < 0)
                return NULL;
            vx = (nx - x0) / dt;
            vy = (ny - y0) / dt;
        }
        if (vx != ox || vy != oy) {
            PyObject *v = Py_BuildValue("(dd)", vx, vy);
            if (v == NULL)
                return NULL;
            PyList_SetItem(velocity, i, v); /* steals v */
        }
    }
    Py_RETURN_TRUE;
}

static PyMethodDef methods[] = {
    {"set_strict", (PyCFunction)k_set_strict, METH_O,
     "set_strict(flag): whether inputs without the interface are an error."},
    {"move_robots", (PyCFunction)(void (*)(void))k_move_robots, METH_FASTCALL,
     "move_robots(xs, ys, hs, moved, velocity, headings, speeds, constants): "
     "World.move_robots, natively; False when it leaves the step to World."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kinematics", "World.move_robots, natively, bit for bit.", -1,
    methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC
PyInit__kinematics(void)
{
    PyObject *math = PyImport_ImportModule("math");
    if (math == NULL)
        return NULL;
    math_hypot = PyObject_GetAttrString(math, "hypot");
    Py_DECREF(math);
    if (math_hypot == NULL)
        return NULL;
    return PyModule_Create(&module);
}
