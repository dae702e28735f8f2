/* Compiled fast path of the serial frame decoder (hoov_edge.transport.codec.SerialFrameDecoder).
 *
 * The wristband sends ~107 COBS/CRC frames a second over USB serial (PROTOCOL.md section 1); in Python the
 * split, COBS decode, CRC and header parse of one 4-sample IMU_BATCH cost ~20 us warm and 3-5x that when
 * the process wakes up cold, once per frame. This module does that work for the common case only: a
 * complete, intact IMU_BATCH frame becomes a tuple of its header fields and sample bytes. Everything else
 * (other message types, any frame that fails COBS, CRC, length or value checks) is handed back as the raw
 * frame for the Python decoder to decode or to count and describe, so the error reasons and texts stay the
 * Python codec's. A run of bytes without a delimiter longer than MAX_ENCODED comes back as its length
 * (the Python decoder counts it as `oversized`).
 *
 * Decoder().feed(data) -> list of, in stream order:
 *   (flags, seq, first_sample_index, t0, period_ns, samples)   an intact IMU_BATCH; samples: bytes, 12 n
 *                                                              (int16 little-endian, n rows of 6)
 *   bytes                                                      any other non-empty frame (no delimiter)
 *   int                                                        an oversized run of that many bytes
 * Decoder().reset() drops a partial frame. imu_payload(payload) does the same for one unframed payload
 * (a BLE notification): the tuple, or None for anything decode() must look at. No allocation besides
 * the Python objects returned.
 * C11. The CRC, the COBS decoder and the wire constants are the firmware core's (firmware/core: the same
 * code the wristband runs, held to firmware/protocol/vectors.json); setup.py compiles those sources in.
 * The constants are checked against the Python codec's at first use (codec._decoder_self_check).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <stdint.h>
#include <string.h>

#include "hoov/cobs.h"
#include "hoov/crc16.h"
#include "hoov/error.h"
#include "hoov/protocol.h"

/* The wire constants are the firmware core's (firmware/core/include/hoov/protocol.h), as signed sizes. */
#define MAX_PAYLOAD ((Py_ssize_t)HOOV_MAX_PAYLOAD)
#define MAX_ENCODED ((Py_ssize_t)HOOV_MAX_ENCODED)
#define TYPE_IMU_BATCH HOOV_MSG_IMU_BATCH
#define IMU_HEADER_SIZE ((Py_ssize_t)HOOV_IMU_HEADER_SIZE)
#define IMU_SAMPLE_SIZE ((Py_ssize_t)HOOV_IMU_SAMPLE_SIZE)
#define IMU_MAX_SAMPLES HOOV_IMU_MAX_SAMPLES

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* An IMU_BATCH payload (no framing, no CRC) -> its tuple, or NULL with no error set when it is anything
 * else or fails a check decode() makes (the caller hands it to Python), or NULL with an error set. */
static PyObject *imu_payload_fields(const uint8_t *raw, Py_ssize_t len, int *other)
{
    *other = 1;
    if (len > MAX_PAYLOAD || len < IMU_HEADER_SIZE || raw[0] != TYPE_IMU_BATCH) {
        return NULL;
    }
    unsigned ns = raw[16];
    uint32_t period_ns = le32(raw + 12);
    if (ns < 1 || ns > IMU_MAX_SAMPLES || len != IMU_HEADER_SIZE + IMU_SAMPLE_SIZE * (Py_ssize_t)ns ||
        period_ns == 0) {
        return NULL;
    }
    *other = 0;
    return Py_BuildValue("(IIkkky#)", (unsigned)raw[1], (unsigned)(raw[2] | (raw[3] << 8)),
                         (unsigned long)le32(raw + 4), (unsigned long)le32(raw + 8),
                         (unsigned long)period_ns, (const char *)(raw + IMU_HEADER_SIZE),
                         (Py_ssize_t)(IMU_SAMPLE_SIZE * ns));
}

/* One frame body (no delimiter, 1..MAX_ENCODED bytes) -> the IMU tuple, or NULL with no error set when
 * the frame is anything else (the caller hands it to Python), or NULL with an error set (no memory). */
static PyObject *imu_fast(const uint8_t *c, Py_ssize_t n, int *other)
{
    uint8_t raw[HOOV_MAX_ENCODED];
    size_t o = 0;
    *other = 1;
    /* the firmware core's COBS and CRC (firmware/core/src/cobs.c, crc16.c): any fault goes to Python */
    if (hoov_cobs_decode(c, (size_t)n, raw, sizeof raw, &o) != HOOV_OK || o < 1u + HOOV_CRC_SIZE) {
        return NULL;
    }
    size_t len = o - HOOV_CRC_SIZE;
    uint16_t want = (uint16_t)(raw[len] | (raw[len + 1] << 8));
    if (hoov_crc16(HOOV_CRC16_INIT, raw, len) != want) {
        return NULL;
    }
    return imu_payload_fields(raw, (Py_ssize_t)len, other);
}

typedef struct {
    PyObject_HEAD
    uint8_t buf[MAX_ENCODED]; /* the partial frame carried to the next feed */
    Py_ssize_t len;           /* bytes in buf */
    int discarding;           /* an oversized run was reported: drop bytes up to the next delimiter */
} Decoder;

/* Append one finished frame body (or its outcome) to out; 0 or -1 with an error set. */
static int emit(PyObject *out, const uint8_t *c, Py_ssize_t n)
{
    PyObject *item;
    if (n == 0) {
        return 0; /* idle / sync delimiter */
    }
    if (n > MAX_ENCODED) {
        item = PyLong_FromSsize_t(n);
    } else {
        int other;
        item = imu_fast(c, n, &other);
        if (item == NULL && other && !PyErr_Occurred()) {
            item = PyBytes_FromStringAndSize((const char *)c, n);
        }
    }
    if (item == NULL) {
        return -1;
    }
    int rc = PyList_Append(out, item);
    Py_DECREF(item);
    return rc;
}

static PyObject *Decoder_feed(Decoder *self, PyObject *arg)
{
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0) {
        return NULL;
    }
    const uint8_t *d = (const uint8_t *)view.buf;
    Py_ssize_t n = view.len, start = 0;
    PyObject *out = PyList_New(0);
    if (out == NULL) {
        PyBuffer_Release(&view);
        return NULL;
    }
    for (;;) {
        const uint8_t *z = (start < n) ? memchr(d + start, 0, (size_t)(n - start)) : NULL;
        if (z == NULL) {
            break;
        }
        Py_ssize_t end = z - d, part = end - start;
        int rc = 0;
        if (self->discarding) {
            self->discarding = 0;
            self->len = 0;
        } else if (self->len > 0) {
            Py_ssize_t total = self->len + part;
            if (total > MAX_ENCODED) {
                rc = emit(out, NULL, total); /* reported by its length only */
            } else {
                memcpy(self->buf + self->len, d + start, (size_t)part);
                rc = emit(out, self->buf, total);
            }
            self->len = 0;
        } else {
            rc = emit(out, d + start, part);
        }
        if (rc < 0) {
            Py_DECREF(out);
            PyBuffer_Release(&view);
            return NULL;
        }
        start = end + 1;
    }
    Py_ssize_t tail = n - start;
    if (!self->discarding && tail > 0) {
        Py_ssize_t total = self->len + tail;
        if (total > MAX_ENCODED) {
            if (emit(out, NULL, total) < 0) { /* reported by its length only, as in the loop */
                Py_DECREF(out);
                PyBuffer_Release(&view);
                return NULL;
            }
            self->len = 0;
            self->discarding = 1;
        } else {
            memcpy(self->buf + self->len, d + start, (size_t)tail);
            self->len = total;
        }
    }
    PyBuffer_Release(&view);
    return out;
}

static PyObject *Decoder_reset(Decoder *self, PyObject *Py_UNUSED(ignored))
{
    self->len = 0;
    self->discarding = 0;
    Py_RETURN_NONE;
}

static PyObject *Decoder_new(PyTypeObject *type, PyObject *args, PyObject *kwds)
{
    if (PyTuple_GET_SIZE(args) != 0 || (kwds != NULL && PyDict_GET_SIZE(kwds) != 0)) {
        PyErr_SetString(PyExc_TypeError, "Decoder() takes no arguments");
        return NULL;
    }
    Decoder *self = (Decoder *)type->tp_alloc(type, 0);
    if (self != NULL) {
        self->len = 0;
        self->discarding = 0;
    }
    return (PyObject *)self;
}

static PyObject *Decoder_pending(Decoder *self, void *Py_UNUSED(closure))
{
    return PyLong_FromSsize_t(self->len);
}

static PyMethodDef Decoder_methods[] = {
    {"feed", (PyCFunction)Decoder_feed, METH_O, "bytes read from the port -> frames and outcomes"},
    {"reset", (PyCFunction)Decoder_reset, METH_NOARGS, "drop any partial frame"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef Decoder_getset[] = {
    {"pending", (getter)Decoder_pending, NULL, "bytes of the partial frame held", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyTypeObject DecoderType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hoov_edge.transport._cwire.Decoder",
    .tp_basicsize = sizeof(Decoder),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "COBS/CRC serial frame splitter with a compiled path for intact IMU_BATCH frames",
    .tp_new = Decoder_new,
    .tp_methods = Decoder_methods,
    .tp_getset = Decoder_getset,
};

static PyObject *crc16_py(PyObject *Py_UNUSED(mod), PyObject *arg)
{
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0) {
        return NULL;
    }
    uint16_t c = hoov_crc16(HOOV_CRC16_INIT, (const uint8_t *)view.buf, (size_t)view.len);
    PyBuffer_Release(&view);
    return PyLong_FromUnsignedLong(c);
}

static PyObject *imu_payload_py(PyObject *Py_UNUSED(mod), PyObject *arg)
{
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0) {
        return NULL;
    }
    int other;
    PyObject *out = imu_payload_fields((const uint8_t *)view.buf, view.len, &other);
    PyBuffer_Release(&view);
    if (out == NULL && other && !PyErr_Occurred()) {
        Py_RETURN_NONE;
    }
    return out;
}

static PyMethodDef module_methods[] = {
    {"crc16", crc16_py, METH_O, "CRC-16/CCITT-FALSE of a bytes-like object"},
    {"imu_payload", imu_payload_py, METH_O,
     "an unframed payload (a BLE notification) -> the IMU tuple if it is an intact IMU_BATCH, else None"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef cwire_module = {
    PyModuleDef_HEAD_INIT, "_cwire", "Compiled fast path of the serial frame decoder.", -1,
    module_methods,        NULL,     NULL,                                             NULL,
    NULL,
};

PyMODINIT_FUNC PyInit__cwire(void)
{
    if (PyType_Ready(&DecoderType) < 0) {
        return NULL;
    }
    PyObject *m = PyModule_Create(&cwire_module);
    if (m == NULL) {
        return NULL;
    }
    Py_INCREF(&DecoderType);
    if (PyModule_AddObject(m, "Decoder", (PyObject *)&DecoderType) < 0 ||
        PyModule_AddIntConstant(m, "MAX_PAYLOAD", (long)MAX_PAYLOAD) < 0 ||
        PyModule_AddIntConstant(m, "MAX_ENCODED", (long)MAX_ENCODED) < 0 ||
        PyModule_AddIntConstant(m, "IMU_HEADER_SIZE", (long)IMU_HEADER_SIZE) < 0 ||
        PyModule_AddIntConstant(m, "IMU_SAMPLE_SIZE", (long)IMU_SAMPLE_SIZE) < 0 ||
        PyModule_AddIntConstant(m, "IMU_MAX_SAMPLES", IMU_MAX_SAMPLES) < 0 ||
        PyModule_AddIntConstant(m, "TYPE_IMU_BATCH", TYPE_IMU_BATCH) < 0) {
        Py_DECREF(&DecoderType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
