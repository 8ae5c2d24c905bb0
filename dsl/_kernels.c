/* Native versions of the vocabulary's hottest built-ins and of the auction's hot path
   (dsl/vocabulary/, dsl/runtime/auction.py; loaded by dsl/native.py).

   Each function does, operation for operation, what its Python reference does, with the
   arithmetic CPython uses for complex numbers (complexobject.c: a float operand is made a
   complex with imaginary part 0.0, abs() is the C library's hypot), so the two give the same
   bits. Whenever an input is not what the fast path handles (a value that is not finite, a
   result that overflows, an auction the fast path does not run) the call is handed to the Python
   reference, which then gives its result or raises its error. An input that does not have the
   interface a kernel takes (the wrong type, a tuple of the wrong size) is handed over too, or,
   after set_strict(True) (TEAMPLAY_NATIVE_STRICT=1), is an error: the tests run so, and a
   caller that drifts from the interface cannot silently lose the fast path.
   tests/dsl/test_kernels.py checks the two agree.

   Built as an optional extension: without a C compiler teamplay runs the Python references. */

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <errno.h>
#include <math.h>

#include "../engine/_strict.h"

/* the kernels' Python references, and (RANKED_RECORD) the field names of the record a
   ranked step's decision is written as (runtime/records.RankedRecord), registered by name */
enum { CLEARANCE, T_ALIGN, CELL, AVOID, HEARD, LISTEN, ASSIGN, CLAIMS, RANKED_RECORD, KERNELS };
static const char *const kernel_names[KERNELS] = {
    "clearance", "t_align", "cell", "avoid", "heard", "listen", "assign", "claims",
    "ranked_record",
};
static PyObject *fallbacks[KERNELS];

static PyObject *
fall_back(int kernel, PyObject *const *args, Py_ssize_t nargs)
{
    PyObject *fn = fallbacks[kernel];
    if (fn == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "teamplay kernels: no Python reference registered");
        return NULL;
    }
    return PyObject_Vectorcall(fn, args, nargs, NULL);
}

/* an input without the kernel's interface: the reference takes it, or, when strict, an error */
static PyObject *
decline(int kernel, PyObject *const *args, Py_ssize_t nargs)
{
    if (strict) {
        PyErr_Format(PyExc_RuntimeError,
                     "teamplay native kernel `%s` declined its inputs: they do not have the "
                     "interface it takes (TEAMPLAY_NATIVE_STRICT is set)",
                     kernel_names[kernel]);
        return NULL;
    }
    return fall_back(kernel, args, nargs);
}

/* the fast path goes on when `r` is 1; 0 (a value it does not handle) hands the call to the
   reference, -1 (not the type the interface takes) declines it */
#define NEED(r, k)                                                                             \
    do {                                                                                       \
        int need_ = (r);                                                                       \
        if (need_ <= 0)                                                                        \
            return need_ < 0 ? decline((k), args, nargs) : fall_back((k), args, nargs);        \
    } while (0)

/* a float argument: 1 when finite, 0 when not, -1 when not exactly a float (an int or a
   subclass) */
static inline int
get_float(PyObject *o, double *out)
{
    if (!PyFloat_CheckExact(o))
        return -1;
    *out = PyFloat_AS_DOUBLE(o);
    return isfinite(*out);
}

/* a complex argument: 1 when both parts are finite, 0 when not, -1 when not exactly a complex */
static inline int
get_complex(PyObject *o, double *re, double *im)
{
    if (!PyComplex_CheckExact(o))
        return -1;
    Py_complex z = ((PyComplexObject *)o)->cval;
    *re = z.real;
    *im = z.imag;
    return isfinite(z.real) && isfinite(z.imag);
}

static inline int
is_sequence(PyObject *o)
{
    return PyList_CheckExact(o) || PyTuple_CheckExact(o);
}

/* abs() of a complex with finite parts; 0 when the result overflows (Python raises there) */
static inline int
c_abs(double re, double im, double *out)
{
    *out = hypot(re, im);
    return isfinite(*out);
}

/* clearance(v, robots, start, radius, cap): vocabulary.costs._clearance */
static PyObject *
k_clearance(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double vx, vy, sx, sy, radius, cap;
    if (nargs != 5 || !is_sequence(args[1]))
        return decline(CLEARANCE, args, nargs);
    NEED(get_complex(args[0], &vx, &vy), CLEARANCE);
    NEED(get_complex(args[2], &sx, &sy), CLEARANCE);
    NEED(get_float(args[3], &radius), CLEARANCE);
    NEED(get_float(args[4], &cap), CLEARANCE);
    PyObject *robots = args[1];
    Py_ssize_t n = PySequence_Fast_GET_SIZE(robots);
    PyObject **items = PySequence_Fast_ITEMS(robots);
    vx = vx - sx;
    vy = vy - sy;
    double length2 = vx * vx + vy * vy;
    double best = cap;
    if (!isfinite(length2))
        return fall_back(CLEARANCE, args, nargs);
    for (Py_ssize_t i = 0; i < n; i++) {
        double rx, ry, d;
        NEED(get_complex(items[i], &rx, &ry), CLEARANCE);
        rx = rx - sx;
        ry = ry - sy;
        if (length2 == 0.0) {
            if (!c_abs(rx, ry, &d))
                return fall_back(CLEARANCE, args, nargs);
        }
        else {
            /* t = (r * conj(v)).real / length2; conj(v) = (vx, -vy) */
            double t = (rx * vx - ry * (-vy)) / length2;
            double f = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
            /* r - v * f, with f as the complex (f, 0.0) */
            double px = vx * f - vy * 0.0;
            double py = vx * 0.0 + vy * f;
            if (!c_abs(rx - px, ry - py, &d))
                return fall_back(CLEARANCE, args, nargs);
        }
        if (d < best + radius)
            best = d - radius;
    }
    return PyFloat_FromDouble(best > 0.0 ? best : 0.0);
}

/* t_align(v, then, heading, turn_rate): vocabulary.costs._t_align */
static PyObject *
k_t_align(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double vx, vy, heading, turn_rate, a;
    if (nargs != 4)
        return decline(T_ALIGN, args, nargs);
    NEED(get_complex(args[0], &vx, &vy), T_ALIGN);
    NEED(get_float(args[2], &heading), T_ALIGN);
    NEED(get_float(args[3], &turn_rate), T_ALIGN);
    if (turn_rate == 0.0)
        return fall_back(T_ALIGN, args, nargs);
    /* cmath.phase raises when atan2 reports a range error (an angle that underflows) */
    errno = 0;
    if (args[1] == Py_None) {
        a = fmod(atan2(vy, vx) - heading + Py_MATH_PI, 2 * Py_MATH_PI);
    }
    else {
        double tx, ty;
        NEED(get_complex(args[1], &tx, &ty), T_ALIGN);
        tx = tx - vx;
        ty = ty - vy;
        if (!isfinite(tx) || !isfinite(ty))
            return fall_back(T_ALIGN, args, nargs);
        a = fmod(atan2(ty, tx) - atan2(vy, vx) + Py_MATH_PI, 2 * Py_MATH_PI);
    }
    if (errno != 0 || !isfinite(a))
        return fall_back(T_ALIGN, args, nargs);
    if (a <= 0.0)
        a += 2 * Py_MATH_PI;
    return PyFloat_FromDouble(fabs(a - Py_MATH_PI) / turn_rate);
}

/* cell(point, attack, half_length, half_width): vocabulary.geometry._cell */
static PyObject *
k_cell(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double px, py, attack, half_length, half_width;
    if (nargs != 4)
        return decline(CELL, args, nargs);
    NEED(get_complex(args[0], &px, &py), CELL);
    NEED(get_float(args[1], &attack), CELL);
    NEED(get_float(args[2], &half_length), CELL);
    NEED(get_float(args[3], &half_width), CELL);
    if (half_length == 0.0 || half_width == 0.0)
        return fall_back(CELL, args, nargs);
    double x = px * attack, y = py * attack;
    double column = floor((x + half_length) / (half_length / 2));
    double row = floor((y + half_width) / (2 * half_width / 3));
    if (!isfinite(column) || !isfinite(row))
        return fall_back(CELL, args, nargs);
    /* as the reference, in integers (math.floor gives ints: floor(-0.0) is 0, not -0.0) */
    long c = column < 0 ? 0 : column > 3 ? 3 : (long)column;
    long r = row < 0 ? 0 : row > 2 ? 2 : (long)row;
    return PyFloat_FromDouble((double)(4 * r + c));
}

/* avoid(robots, sphere, safety, radius): vocabulary.schemas._avoid */
static PyObject *
k_avoid(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double sphere, safety, radius;
    if (nargs != 4 || !is_sequence(args[0]))
        return decline(AVOID, args, nargs);
    NEED(get_float(args[1], &sphere), AVOID);
    NEED(get_float(args[2], &safety), AVOID);
    NEED(get_float(args[3], &radius), AVOID);
    if (sphere == safety)
        return fall_back(AVOID, args, nargs);
    PyObject *robots = args[0];
    Py_ssize_t n = PySequence_Fast_GET_SIZE(robots);
    PyObject **items = PySequence_Fast_ITEMS(robots);
    double tx = 0.0, ty = 0.0, biggest = 0.0;
    for (Py_ssize_t i = 0; i < n; i++) {
        double rx, ry, centre, d, strength;
        NEED(get_complex(items[i], &rx, &ry), AVOID);
        if (!c_abs(rx, ry, &centre))
            return fall_back(AVOID, args, nargs);
        if (centre == 0.0)
            continue;
        d = centre - radius;
        if (d < 0.0)
            d = 0.0;
        if (d < safety)
            strength = 1e14;
        else if (d < sphere)
            strength = (sphere - d) / (sphere - safety);
        else
            continue;
        /* v / centre, with centre as the complex (centre, 0.0): CPython's quotient */
        double ratio = 0.0 / centre;
        double denom = centre + 0.0 * ratio;
        double qx = (rx + ry * ratio) / denom;
        double qy = (ry - rx * ratio) / denom;
        /* times strength, as the complex (strength, 0.0) */
        tx = tx - (qx * strength - qy * 0.0);
        ty = ty - (qx * 0.0 + qy * strength);
        if (strength > biggest)
            biggest = strength;
    }
    double length;
    if (!isfinite(tx) || !isfinite(ty) || !c_abs(tx, ty, &length))
        return fall_back(AVOID, args, nargs);
    if (length > 1.0) {
        double ratio = 0.0 / length;
        double denom = length + 0.0 * ratio;
        double qx = (tx + ty * ratio) / denom;
        double qy = (ty - tx * ratio) / denom;
        tx = qx * biggest - qy * 0.0;
        ty = qx * 0.0 + qy * biggest;
    }
    return PyComplex_FromDoubles(tx, ty);
}

/* ------------------------------------------------------------------ the auction's hot path */

static PyObject *str_heard, *str_step, *str_memory_steps, *str_players, *str_keys, *str_rest,
    *str_optimal, *str_match, *str_current, *str_claim;

/* a small non-negative int (a player number, a step count) */
static inline int
get_index(PyObject *o, long *out, long top)
{
    if (!PyLong_CheckExact(o))
        return 0;
    int overflow;
    *out = PyLong_AsLongAndOverflow(o, &overflow);
    return !overflow && *out >= 0 && *out < top;
}

/* the state's (heard, step, memory_steps); 0 (no error set) when they are not plain; *heard is
   a new reference whenever it is set */
static int
get_state(PyObject *state, PyObject **heard, long *now, long *memory_steps)
{
    PyObject *h = PyObject_GetAttr(state, str_heard);
    if (h == NULL)
        return -1;
    if (!PyDict_CheckExact(h)) {
        Py_DECREF(h);
        return 0;
    }
    *heard = h;
    PyObject *s = PyObject_GetAttr(state, str_step);
    if (s == NULL)
        return -1;
    int ok = get_index(s, now, LONG_MAX);
    Py_DECREF(s);
    if (!ok)
        return 0;
    PyObject *m = PyObject_GetAttr(state, str_memory_steps);
    if (m == NULL)
        return -1;
    ok = get_index(m, memory_steps, LONG_MAX);
    Py_DECREF(m);
    return ok;
}

/* the message a teammate broadcast within memory_steps, or NULL (borrowed; -1 on a shape the
   fast path does not handle) */
static int
fresh_message(PyObject *heard, PyObject *player, long now, long memory_steps, PyObject **out)
{
    PyObject *entry = PyDict_GetItemWithError(heard, player);
    *out = NULL;
    if (entry == NULL)
        return PyErr_Occurred() ? -1 : 1;
    long at;
    if (!PyTuple_CheckExact(entry) || PyTuple_GET_SIZE(entry) != 2 ||
        !get_index(PyTuple_GET_ITEM(entry, 0), &at, LONG_MAX) ||
        !PyDict_CheckExact(PyTuple_GET_ITEM(entry, 1)))
        return -1;
    if (now - at <= memory_steps)
        *out = PyTuple_GET_ITEM(entry, 1);
    return 1;
}

static PyObject *
heard_value(PyObject *const *args, Py_ssize_t nargs, PyObject **heard)
{
    PyObject *message;
    long now, memory_steps;
    if (nargs != 3)
        return decline(HEARD, args, nargs);
    int ok = get_state(args[0], heard, &now, &memory_steps);
    if (ok < 0)
        return NULL;
    if (ok == 0)
        return decline(HEARD, args, nargs);
    ok = fresh_message(*heard, args[1], now, memory_steps, &message);
    if (ok < 0) {
        if (PyErr_Occurred())
            return NULL;
        return decline(HEARD, args, nargs);
    }
    if (message != NULL) {
        PyObject *value = PyDict_GetItemWithError(message, args[2]);
        if (value != NULL)
            return Py_NewRef(value);
        if (PyErr_Occurred())
            return NULL;
    }
    return PyFloat_FromDouble(Py_HUGE_VAL);
}

/* heard(state, player, name): runtime.auction._heard */
static PyObject *
k_heard(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    PyObject *heard = NULL;
    PyObject *result = heard_value(args, nargs, &heard);
    Py_XDECREF(heard);
    return result;
}

/* listen(state, percept, inbox): runtime.auction._listen */
static PyObject *
k_listen(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 3 || !PyDict_CheckExact(args[2]))
        return decline(LISTEN, args, nargs);
    PyObject *heard = PyObject_GetAttr(args[0], str_heard);
    if (heard == NULL)
        return NULL;
    if (!PyDict_CheckExact(heard)) {
        Py_DECREF(heard);
        return decline(LISTEN, args, nargs);
    }
    PyObject *step = PyObject_GetAttr(args[1], str_step);
    if (step == NULL || PyObject_SetAttr(args[0], str_step, step) < 0) {
        Py_XDECREF(step);
        Py_DECREF(heard);
        return NULL;
    }
    Py_ssize_t pos = 0;
    PyObject *player, *message;
    while (PyDict_Next(args[2], &pos, &player, &message)) {
        PyObject *entry = PyTuple_Pack(2, step, message);
        if (entry == NULL || PyDict_SetItem(heard, player, entry) < 0) {
            Py_XDECREF(entry);
            Py_DECREF(step);
            Py_DECREF(heard);
            return NULL;
        }
        Py_DECREF(entry);
    }
    Py_DECREF(step);
    Py_DECREF(heard);
    Py_RETURN_NONE;
}

#define MAX_PLAYERS 64
#define MAX_STEPS 16
#define VALUES_PER_STEP 4 /* key, below, margin, fallback point: runtime/auction.py */
#define PLAN_FIELDS 8     /* kind, role, players, count, heard, fallback, roles, costs */

/* assign(me, mates, plan, values, memory, state, robots[, why]): runtime/auction._assign, for auctions
   made of "players" steps, "rest" steps and "keys" steps that choose one robot by a broadcast
   let or by sensed distances to a point. Anything else (an "optimal" step, several winners, a
   key that is not a float, a step where no free teammate is heard and the fallback point
   decides) goes to the reference before anything is written, so it starts from the same
   memory. `plan` is a tuple of PlanStep named tuples, `values` the flat tuple of each step's
   (key, below, margin, fallback point). `why`, a list, receives what each keys step decided,
   as the reference's _why_keys says, once the whole auction has run. */
struct heard_state;
static PyObject *assign(PyObject *const *args, Py_ssize_t nargs, struct heard_state *h);
/* what a keys step decided, for the trace: the winner, the best of the others (-1: none) and
   their ranked keys, my own key, the margin, last step's winners */
struct decision {
    long winner, rival;
    double winner_key, rival_key, mine, margin;
    unsigned long long previous;
};

static int
same_word(PyObject *kind, PyObject *word)
{
    return kind == word || PyUnicode_Compare(kind, word) == 0;
}

/* the keys of a "keys" step (mine first, then each teammate's), ranked by a broadcast let:
   1, or 0 (a value the fast path leaves to the reference), or -1 (not the interface), or -2
   (an error is set) */
struct heard_state {
    PyObject *heard; /* the state's broadcasts, once read (a new reference) */
    long now, memory_steps;
};

static int
heard_keys(PyObject *name, PyObject *mine, PyObject *state, struct heard_state *h,
           PyObject **mate_items, long *players, Py_ssize_t team, unsigned long long free,
           double *keys)
{
    if (!PyFloat_CheckExact(mine))
        return 0;
    keys[0] = PyFloat_AS_DOUBLE(mine);
    if (h->heard == NULL) {
        int ok = get_state(state, &h->heard, &h->now, &h->memory_steps);
        if (ok <= 0)
            return ok < 0 ? -2 : -1;
    }
    for (Py_ssize_t i = 0; i < team; i++) {
        PyObject *message;
        keys[1 + i] = Py_HUGE_VAL;
        if (!(free >> players[i] & 1))
            continue; /* (the reference does not read it) */
        int ok = fresh_message(h->heard, mate_items[i], h->now, h->memory_steps, &message);
        if (ok < 0)
            return PyErr_Occurred() ? -2 : -1;
        if (message != NULL) {
            PyObject *value = PyDict_GetItemWithError(message, name);
            if (value == NULL && PyErr_Occurred())
                return -2;
            if (value != NULL) {
                if (!PyFloat_CheckExact(value))
                    return 0;
                keys[1 + i] = PyFloat_AS_DOUBLE(value);
            }
        }
    }
    return 1;
}

/* the keys of a "keys" step ranked by sensed distance to a point: my distance, then each
   sensed teammate's; *ranked is how many there are; 1, 0 or -1 as heard_keys */
static int
sensed_keys(PyObject *point, PyObject *robots, Py_ssize_t team, double *keys, Py_ssize_t *ranked)
{
    double px, py;
    if (!is_sequence(robots))
        return -1;
    int ok = get_complex(point, &px, &py);
    if (ok <= 0)
        return ok;
    if (!c_abs(px, py, &keys[0]))
        return 0;
    Py_ssize_t sensed = PySequence_Fast_GET_SIZE(robots);
    PyObject **items = PySequence_Fast_ITEMS(robots);
    *ranked = 1 + (sensed < team ? sensed : team); /* the reference zips keys with the team */
    for (Py_ssize_t i = 0; i + 1 < *ranked; i++) {
        double rx, ry;
        ok = get_complex(items[i], &rx, &ry);
        if (ok <= 0)
            return ok;
        if (!c_abs(px - rx, py - ry, &keys[1 + i]))
            return 0;
    }
    return 1;
}

/* the claimers of step `index` (runtime/auction._claims), as a bit set; 1, or -1 (not the
   interface), -2 (error) */
static int
remembered(PyObject *memory, Py_ssize_t index, unsigned long long *previous)
{
    *previous = 0;
    PyObject *key = PyLong_FromSsize_t(index);
    if (key == NULL)
        return -2;
    PyObject *before = PyDict_GetItemWithError(memory, key);
    Py_DECREF(key);
    if (before == NULL)
        return PyErr_Occurred() ? -2 : 1;
    if (!PyTuple_CheckExact(before))
        return -1;
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(before); i++) {
        long q;
        if (!get_index(PyTuple_GET_ITEM(before, i), &q, MAX_PLAYERS))
            return -1;
        *previous |= 1ULL << q;
    }
    return 1;
}

/* hand the call over: -2, an error is set; -1, not the interface; 0, a value the fast path
   does not handle */
#define HAND_OVER(r)                                                                           \
    do {                                                                                       \
        int r_ = (r);                                                                          \
        if (r_ == -2)                                                                          \
            return NULL;                                                                       \
        return r_ == -1 ? decline(ASSIGN, args, nargs) : fall_back(ASSIGN, args, nargs);       \
    } while (0)

/* a number in thousandths, truncated (util/numbers.milli), or None for inf and nan */
static PyObject *
milli(double value)
{
    double scaled = value * 1e3;
    if (!isfinite(scaled))
        Py_RETURN_NONE;
    return PyLong_FromDouble(scaled);
}

/* a list of the players in a bit set, in increasing order */
static PyObject *
players_of(unsigned long long set)
{
    PyObject *out = PyList_New(0);
    for (long q = 0; out != NULL && q < MAX_PLAYERS; q++) {
        if (!(set >> q & 1))
            continue;
        PyObject *number = PyLong_FromLong(q);
        if (number == NULL || PyList_Append(out, number) < 0)
            Py_CLEAR(out);
        Py_XDECREF(number);
    }
    PyObject *tuple = out == NULL ? NULL : PyList_AsTuple(out);
    Py_XDECREF(out);
    return tuple;
}

/* append to `why` what each explained keys step decided, as runtime/auction._why_keys builds
   it: a ranked step's record as the trace holds it, {field: value} with the field names
   runtime/records.RankedRecord registers (step, winners, their keys, rival, its key, mine,
   last winners, margin, sensed), each sequence a tuple */
static int
explain(PyObject *why, const struct decision *decided, const int *explained, Py_ssize_t count)
{
    PyObject *names = fallbacks[RANKED_RECORD];
    if (names == NULL || !PyTuple_CheckExact(names) || PyTuple_GET_SIZE(names) != 9) {
        PyErr_SetString(PyExc_RuntimeError, "teamplay kernels: no ranked_record fields registered");
        return -1;
    }
    for (Py_ssize_t index = 0; index < count; index++) {
        if (!explained[index])
            continue;
        const struct decision *d = &decided[index];
        int won = d->winner >= 0;
        PyObject *items[9] = {
            PyLong_FromSsize_t(index),
            won ? Py_BuildValue("(l)", d->winner) : PyTuple_New(0),
            won ? NULL : PyTuple_New(0),
            PyLong_FromLong(d->rival),
            milli(d->rival_key),
            milli(d->mine),
            players_of(d->previous),
            milli(d->margin),
            Py_NewRef(Py_False),
        };
        if (won) {
            PyObject *key = milli(d->winner_key);
            items[2] = key == NULL ? NULL : PyTuple_Pack(1, key);
            Py_XDECREF(key);
        }
        PyObject *entry = PyDict_New();
        int failed = entry == NULL;
        for (int k = 0; k < 9; k++) {
            failed |= items[k] == NULL;
            if (!failed)
                failed = PyDict_SetItem(entry, PyTuple_GET_ITEM(names, k), items[k]) < 0;
        }
        for (int k = 0; k < 9; k++)
            Py_XDECREF(items[k]);
        if (failed) {
            Py_XDECREF(entry);
            return -1;
        }
        int appended = PyList_Append(why, entry);
        Py_DECREF(entry);
        if (appended < 0)
            return -1;
    }
    return 0;
}

static PyObject *
k_assign(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    struct heard_state h = {NULL, 0, 0};
    PyObject *result = assign(args, nargs, &h);
    Py_XDECREF(h.heard);
    return result;
}

static PyObject *
assign(PyObject *const *args, Py_ssize_t nargs, struct heard_state *h)
{
    if (nargs != 7 && nargs != 8)
        return decline(ASSIGN, args, nargs);
    PyObject *mates = args[1], *plan = args[2], *values = args[3], *memory = args[4];
    PyObject *state = args[5], *robots = args[6], *why = nargs == 8 ? args[7] : Py_None;
    if (why != Py_None && !PyList_CheckExact(why))
        return decline(ASSIGN, args, nargs);
    long me, players[MAX_PLAYERS];
    if (!get_index(args[0], &me, MAX_PLAYERS) || !PyTuple_Check(plan) || !PyTuple_Check(values) ||
        (memory != Py_None && !PyDict_CheckExact(memory)) || !is_sequence(mates))
        return decline(ASSIGN, args, nargs);
    Py_ssize_t team = PySequence_Fast_GET_SIZE(mates);
    Py_ssize_t count = PyTuple_GET_SIZE(plan);
    if (team >= MAX_PLAYERS || count > MAX_STEPS ||
        PyTuple_GET_SIZE(values) != VALUES_PER_STEP * count)
        return decline(ASSIGN, args, nargs);
    PyObject **mate_items = PySequence_Fast_ITEMS(mates);
    unsigned long long free = 1ULL << me;
    for (Py_ssize_t i = 0; i < team; i++) {
        if (!get_index(mate_items[i], &players[i], MAX_PLAYERS))
            return decline(ASSIGN, args, nargs);
        free |= 1ULL << players[i];
    }
    struct decision decided[MAX_STEPS];
    int explained[MAX_STEPS] = {0};
    PyObject *mine = NULL, *last = NULL;
    for (Py_ssize_t index = 0; index < count; index++) {
        if (!free)
            break;
        PyObject *step = PyTuple_GET_ITEM(plan, index);
        if (!PyTuple_Check(step) || PyTuple_GET_SIZE(step) != PLAN_FIELDS ||
            !PyUnicode_CheckExact(PyTuple_GET_ITEM(step, 0)))
            return decline(ASSIGN, args, nargs);
        PyObject *kind = PyTuple_GET_ITEM(step, 0), *role = PyTuple_GET_ITEM(step, 1);
        PyObject *const *value = &PyTuple_GET_ITEM(values, VALUES_PER_STEP * index);
        unsigned long long winners = 0;
        if (same_word(kind, str_rest)) {
            last = role;
            if (mine == NULL && (free >> me & 1))
                mine = role;
            free = 0;
            continue;
        }
        if (same_word(kind, str_players)) {
            PyObject *numbers = PyTuple_GET_ITEM(step, 2);
            if (!PyTuple_CheckExact(numbers))
                return decline(ASSIGN, args, nargs);
            for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(numbers); i++) {
                long q;
                if (!get_index(PyTuple_GET_ITEM(numbers, i), &q, MAX_PLAYERS)) {
                    /* a number no robot has: never free (the reference filters it out too) */
                    if (PyLong_CheckExact(PyTuple_GET_ITEM(numbers, i)))
                        continue;
                    return decline(ASSIGN, args, nargs);
                }
                winners |= free & (1ULL << q);
            }
        }
        else if (same_word(kind, str_keys)) {
            /* one winner, ranked by a broadcast let (`heard` names it) or by sensed
               distances to a point (`heard` is None) */
            double below, margin, keys[MAX_PLAYERS + 1];
            long want;
            PyObject *name = PyTuple_GET_ITEM(step, 4), *fallback = PyTuple_GET_ITEM(step, 5);
            if (!get_index(PyTuple_GET_ITEM(step, 3), &want, LONG_MAX) ||
                (name != Py_None && !PyUnicode_CheckExact(name)) || !PyBool_Check(fallback) ||
                get_float(value[1], &below) < 0 || get_float(value[2], &margin) < 0)
                return decline(ASSIGN, args, nargs);
            below = PyFloat_AS_DOUBLE(value[1]); /* (inf, or nan, the reference compares too) */
            margin = PyFloat_AS_DOUBLE(value[2]);
            if (want != 1)
                return fall_back(ASSIGN, args, nargs);
            Py_ssize_t ranked = 1 + team; /* keys[0] is mine, keys[1 + i] mate i's */
            int ok = name != Py_None
                         ? heard_keys(name, value[0], state, h, mate_items, players, team, free,
                                      keys)
                         : sensed_keys(value[0], robots, team, keys, &ranked);
            if (ok <= 0)
                HAND_OVER(ok);
            unsigned long long previous = 0;
            if (memory != Py_None && margin != 0.0) {
                ok = remembered(memory, index, &previous);
                if (ok <= 0)
                    HAND_OVER(ok);
                /* the holder: the lowest-numbered free claimer (runtime/auction._holders) */
                previous &= free;
                previous &= ~previous + 1;
            }
            /* the free robot with the lowest key below `below`, last step's winners getting
               `margin` off, ties to the lower number; whether a free teammate's key is known;
               and the best of the others, for the trace */
            long best_q = -1, second_q = -1;
            double best_k = 0.0, second_k = Py_HUGE_VAL;
            int known = 0;
            for (Py_ssize_t j = 0; j < ranked; j++) {
                long q = j == 0 ? me : players[j - 1];
                double k = keys[j];
                if (!(free >> q & 1))
                    continue;
                if (j > 0 && k != Py_HUGE_VAL)
                    known = 1;
                if (k < below) {
                    if (previous >> q & 1)
                        k -= margin;
                    if (best_q < 0 || k < best_k || (k == best_k && q < best_q)) {
                        second_q = best_q;
                        second_k = best_k;
                        best_q = q;
                        best_k = k;
                    }
                    else if (second_q < 0 || k < second_k || (k == second_k && q < second_q)) {
                        second_q = q;
                        second_k = k;
                    }
                }
            }
            if (second_q < 0)
                second_k = Py_HUGE_VAL;
            decided[index] = (struct decision){best_q, second_q, best_k, second_k, keys[0],
                                               margin, previous};
            explained[index] = 1;
            if (!known && fallback == Py_True)
                return fall_back(ASSIGN, args, nargs); /* decided by what I sense */
            if (best_q >= 0)
                winners = 1ULL << best_q;
        }
        else if (same_word(kind, str_optimal) || same_word(kind, str_match)) {
            return fall_back(ASSIGN, args, nargs);
        }
        else {
            return decline(ASSIGN, args, nargs);
        }
        last = role;
        if (mine == NULL && (winners >> me & 1))
            mine = role;
        free &= ~winners;
    }
    if (why != Py_None && explain(why, decided, explained, count) < 0)
        return NULL;
    if (mine != NULL)
        return Py_NewRef(mine);
    if (last != NULL)
        return Py_NewRef(last);
    return PyLong_FromLong(0);
}

/* claims(state, me, mates, steps): runtime.auction._claims, for "keys" steps (each step a
   (index, role, kind) tuple); a step of another kind, or a claim that is not an int, goes to
   the reference */
static PyObject *
k_claims(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 4)
        return decline(CLAIMS, args, nargs);
    PyObject *state = args[0], *mates = args[2], *steps = args[3];
    long me;
    if (!get_index(args[1], &me, MAX_PLAYERS) || !is_sequence(mates) ||
        !PyTuple_CheckExact(steps))
        return decline(CLAIMS, args, nargs);
    Py_ssize_t count = PyTuple_GET_SIZE(steps);
    for (Py_ssize_t i = 0; i < count; i++) {
        PyObject *step = PyTuple_GET_ITEM(steps, i);
        if (!PyTuple_CheckExact(step) || PyTuple_GET_SIZE(step) != 3 ||
            !PyUnicode_CheckExact(PyTuple_GET_ITEM(step, 2)))
            return decline(CLAIMS, args, nargs);
        if (!same_word(PyTuple_GET_ITEM(step, 2), str_keys))
            return fall_back(CLAIMS, args, nargs);
    }
    long claim[MAX_PLAYERS];
    int has[MAX_PLAYERS] = {0};
    PyObject *current = PyObject_GetAttr(state, str_current);
    if (current == NULL)
        return NULL;
    int ok = get_index(current, &claim[me], LONG_MAX);
    Py_DECREF(current);
    if (!ok)
        return fall_back(CLAIMS, args, nargs);
    has[me] = 1;
    PyObject *heard = NULL;
    long now, memory_steps;
    ok = get_state(state, &heard, &now, &memory_steps);
    if (ok <= 0) {
        Py_XDECREF(heard);
        return ok < 0 ? NULL : decline(CLAIMS, args, nargs);
    }
    Py_ssize_t team = PySequence_Fast_GET_SIZE(mates);
    PyObject **items = PySequence_Fast_ITEMS(mates);
    for (Py_ssize_t i = 0; i < team; i++) {
        long q;
        PyObject *message;
        if (!get_index(items[i], &q, MAX_PLAYERS)) {
            Py_DECREF(heard);
            return decline(CLAIMS, args, nargs);
        }
        ok = fresh_message(heard, items[i], now, memory_steps, &message);
        if (ok < 0) {
            Py_DECREF(heard);
            return PyErr_Occurred() ? NULL : decline(CLAIMS, args, nargs);
        }
        if (message == NULL)
            continue;
        PyObject *role = PyDict_GetItemWithError(message, str_claim);
        if (role == NULL) {
            if (PyErr_Occurred()) {
                Py_DECREF(heard);
                return NULL;
            }
            continue;
        }
        if (role == Py_None)
            continue;
        if (!get_index(role, &claim[q], LONG_MAX)) {
            Py_DECREF(heard);
            return fall_back(CLAIMS, args, nargs);
        }
        has[q] = 1;
    }
    Py_DECREF(heard);
    PyObject *out = PyDict_New();
    if (out == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < count; i++) {
        PyObject *step = PyTuple_GET_ITEM(steps, i);
        long role;
        if (!get_index(PyTuple_GET_ITEM(step, 1), &role, LONG_MAX)) {
            Py_DECREF(out);
            return fall_back(CLAIMS, args, nargs);
        }
        PyObject *holders = PyList_New(0);
        for (long q = 0; holders != NULL && q < MAX_PLAYERS; q++) {
            if (!has[q] || claim[q] != role)
                continue;
            PyObject *number = PyLong_FromLong(q);
            if (number == NULL || PyList_Append(holders, number) < 0)
                Py_CLEAR(holders);
            Py_XDECREF(number);
        }
        PyObject *tuple = holders == NULL ? NULL : PyList_AsTuple(holders);
        Py_XDECREF(holders);
        if (tuple == NULL || PyDict_SetItem(out, PyTuple_GET_ITEM(step, 0), tuple) < 0) {
            Py_XDECREF(tuple);
            Py_DECREF(out);
            return NULL;
        }
        Py_DECREF(tuple);
    }
    return out;
}

/* register(name, function): the Python reference to hand the inputs a fast path does not
   handle to */
static PyObject *
k_register(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 2 || !PyUnicode_Check(args[0])) {
        PyErr_SetString(PyExc_TypeError, "register(name, function)");
        return NULL;
    }
    for (int i = 0; i < KERNELS; i++) {
        if (PyUnicode_CompareWithASCIIString(args[0], kernel_names[i]) == 0) {
            Py_XSETREF(fallbacks[i], Py_NewRef(args[1]));
            Py_RETURN_NONE;
        }
    }
    PyErr_Format(PyExc_KeyError, "no kernel named %R", args[0]);
    return NULL;
}

/* length(x): vocabulary.numbers.length, abs() total on every float: CPython's complex abs
   (_Py_c_abs: an infinite part gives inf, else a nan part nan, else hypot) without the
   OverflowError it raises when hypot of finite parts overflows; that is inf here too */
static PyObject *
k_length(PyObject *self, PyObject *x)
{
    if (PyComplex_CheckExact(x)) {
        Py_complex z = ((PyComplexObject *)x)->cval;
        double r;
        if (isinf(z.real))
            r = fabs(z.real);
        else if (isinf(z.imag))
            r = fabs(z.imag);
        else if (isnan(z.real) || isnan(z.imag))
            r = Py_NAN;
        else
            r = hypot(z.real, z.imag);
        return PyFloat_FromDouble(r);
    }
    if (PyFloat_CheckExact(x))
        return PyFloat_FromDouble(fabs(PyFloat_AS_DOUBLE(x)));
    PyObject *result = PyNumber_Absolute(x);
    if (result == NULL && PyErr_ExceptionMatches(PyExc_OverflowError)) {
        PyErr_Clear();
        return PyFloat_FromDouble(Py_HUGE_VAL);
    }
    return result;
}

static PyMethodDef methods[] = {
    {"length", (PyCFunction)k_length, METH_O,
     "length(x): abs(x), inf where a complex abs would overflow (vocabulary.numbers.length)."},
    {"clearance", (PyCFunction)(void (*)(void))k_clearance, METH_FASTCALL,
     "clearance(v, robots, start, radius, cap): vocabulary.costs._clearance, natively."},
    {"t_align", (PyCFunction)(void (*)(void))k_t_align, METH_FASTCALL,
     "t_align(v, then, heading, turn_rate): vocabulary.costs._t_align, natively."},
    {"cell", (PyCFunction)(void (*)(void))k_cell, METH_FASTCALL,
     "cell(point, attack, half_length, half_width): vocabulary.geometry._cell, natively."},
    {"avoid", (PyCFunction)(void (*)(void))k_avoid, METH_FASTCALL,
     "avoid(robots, sphere, safety, radius): vocabulary.schemas._avoid, natively."},
    {"heard", (PyCFunction)(void (*)(void))k_heard, METH_FASTCALL,
     "heard(state, player, name): runtime.auction._heard, natively."},
    {"listen", (PyCFunction)(void (*)(void))k_listen, METH_FASTCALL,
     "listen(state, percept, inbox): runtime.auction._listen, natively."},
    {"assign", (PyCFunction)(void (*)(void))k_assign, METH_FASTCALL,
     "assign(me, mates, plan, values, memory, state, robots): runtime.auction._assign, "
     "natively."},
    {"claims", (PyCFunction)(void (*)(void))k_claims, METH_FASTCALL,
     "claims(state, me, mates, steps): runtime.auction._claims, natively."},
    {"set_strict", (PyCFunction)k_set_strict, METH_O,
     "set_strict(flag): whether an input without a kernel's interface is an error."},
    {"register", (PyCFunction)(void (*)(void))k_register, METH_FASTCALL,
     "register(name, function): the Python reference for inputs a fast path does not handle."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernels",
    "Native versions of the vocabulary's hottest built-ins, bit for bit the Python ones.", -1,
    methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC
PyInit__kernels(void)
{
    str_heard = PyUnicode_InternFromString("heard");
    str_optimal = PyUnicode_InternFromString("optimal");
    str_step = PyUnicode_InternFromString("step");
    str_memory_steps = PyUnicode_InternFromString("memory_steps");
    str_players = PyUnicode_InternFromString("players");
    str_keys = PyUnicode_InternFromString("keys");
    str_rest = PyUnicode_InternFromString("rest");
    str_match = PyUnicode_InternFromString("match");
    str_current = PyUnicode_InternFromString("current");
    str_claim = PyUnicode_InternFromString("@role");
    if (!str_heard || !str_optimal || !str_step || !str_memory_steps || !str_players || !str_keys ||
        !str_rest || !str_match || !str_current || !str_claim)
        return NULL;
    return PyModule_Create(&module);
}
