/* What both native modules (engine/_kinematics.c, dsl/_kernels.c) share: the strict flag, and
   set_strict(flag), which engine/native.py calls on each module it loads. Each module that
   includes this has a flag of its own. */

#ifndef TEAMPLAY_STRICT_H
#define TEAMPLAY_STRICT_H

#include <Python.h>

/* whether an input without the module's interface is an error (else: the Python takes it) */
static int strict = 0;

/* set_strict(flag) */
static PyObject *
k_set_strict(PyObject *self, PyObject *flag)
{
    int on = PyObject_IsTrue(flag);
    if (on < 0)
        return NULL;
    strict = on;
    Py_RETURN_NONE;
}

#endif
