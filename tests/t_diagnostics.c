/* ranks: 1 2 */
/* t_diagnostics.c - which code icetGetError reports, and what is printed.
 *
 * Expected behaviour (IceT 2.2's): one process-global stored code; a
 * new diagnostic replaces it only when nothing is stored or when its level
 * number is lower (errors 1 < warnings 3 < debug 7); icetGetError returns
 * and clears it.  Lines are "ICET,<rank>:WARNING: msg" with ALL_NODES,
 * otherwise "ICET:ERROR: msg" on rank 0 only.
 */

#define _POSIX_C_SOURCE 200112L

#include "harness.h"

#include <IceT.h>
#include <IceTDevDiagnostics.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* Captures what IceT prints to stdout between capture_begin and
 * capture_end, so printed lines can be checked without reaching the log. */
static FILE *capture_file = NULL;
static int saved_stdout = -1;

static void capture_begin(void)
{
    fflush(stdout);
    capture_file = tmpfile();
    saved_stdout = dup(fileno(stdout));
    if (capture_file != NULL && saved_stdout >= 0) {
        dup2(fileno(capture_file), fileno(stdout));
    }
}

static void capture_end(char *text, size_t size)
{
    size_t n = 0;
    fflush(stdout);
    if (saved_stdout >= 0) {
        dup2(saved_stdout, fileno(stdout));
        close(saved_stdout);
        saved_stdout = -1;
    }
    text[0] = '\0';
    if (capture_file != NULL) {
        rewind(capture_file);
        n = fread(text, 1, size - 1, capture_file);
        text[n] = '\0';
        fclose(capture_file);
        capture_file = NULL;
    }
}

static void precedence(void)
{
    IceTContext context = icetCreateContext(th_comm());
    icetDiagnostics(ICET_DIAG_OFF);
    icetGetError();

    th_config("diagnostics: nothing stored reads ICET_NO_ERROR");
    TH_CHECK_INT(icetGetError(), ICET_NO_ERROR);
    th_config_end();

    th_config("diagnostics: a warning alone reports its code, then clears");
    icetRaiseWarning(ICET_INVALID_OPERATION, "warning only");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_OPERATION);
    TH_CHECK_INT(icetGetError(), ICET_NO_ERROR);
    th_config_end();

    th_config("diagnostics: an error replaces a stored warning");
    icetRaiseWarning(ICET_INVALID_VALUE, "first a warning");
    icetRaiseError(ICET_BAD_CAST, "then an error");
    TH_CHECK_INT(icetGetError(), ICET_BAD_CAST);
    th_config_end();

    th_config("diagnostics: a warning does not replace a stored error");
    icetRaiseError(ICET_OUT_OF_MEMORY, "an error");
    icetRaiseWarning(ICET_INVALID_VALUE, "then a warning");
    TH_CHECK_INT(icetGetError(), ICET_OUT_OF_MEMORY);
    th_config_end();

    th_config("diagnostics: the first of two errors is kept");
    icetRaiseError(ICET_INVALID_ENUM, "first");
    icetRaiseError(ICET_INVALID_VALUE, "second");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_ENUM);
    th_config_end();

    th_config("diagnostics: the first of two warnings is kept");
    icetRaiseWarning(ICET_INVALID_VALUE, "first");
    icetRaiseWarning(ICET_SANITY_CHECK_FAIL, "second");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_VALUE);
    th_config_end();

    th_config("diagnostics: warning beats debug, error beats both");
    icetRaiseDiagnostic(ICET_INVALID_ENUM, ICET_DIAG_DEBUG, __FILE__,
                        __LINE__, "debug with a code");
    icetRaiseWarning(ICET_INVALID_VALUE, "warning");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_VALUE);
    icetRaiseDiagnostic(ICET_INVALID_ENUM, ICET_DIAG_DEBUG, __FILE__,
                        __LINE__, "debug with a code");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_ENUM);
    icetRaiseDiagnostic(ICET_INVALID_ENUM, ICET_DIAG_DEBUG, __FILE__,
                        __LINE__, "debug");
    icetRaiseWarning(ICET_INVALID_VALUE, "warning");
    icetRaiseError(ICET_BAD_CAST, "error");
    TH_CHECK_INT(icetGetError(), ICET_BAD_CAST);
    th_config_end();

    th_config("diagnostics: a debug message without a code records nothing");
    icetRaiseDiagnostic(ICET_NO_ERROR, ICET_DIAG_DEBUG, __FILE__, __LINE__,
                        "plain debug");
    TH_CHECK_INT(icetGetError(), ICET_NO_ERROR);
    icetRaiseDiagnostic(ICET_NO_ERROR, ICET_DIAG_DEBUG, __FILE__, __LINE__,
                        "plain debug");
    icetRaiseWarning(ICET_INVALID_VALUE, "warning after debug");
    TH_CHECK_INT(icetGetError(), ICET_INVALID_VALUE);
    th_config_end();

    th_config("diagnostics: the code is process-global, not per context");
    {
        IceTContext other = icetCreateContext(th_comm());
        icetDiagnostics(ICET_DIAG_OFF);
        icetRaiseError(ICET_INVALID_ENUM, "raised in the second context");
        icetSetContext(context);
        TH_CHECK_INT(icetGetError(), ICET_INVALID_ENUM);
        icetDestroyContext(other);
    }
    th_config_end();

    th_config("diagnostics: icetDiagnostics stores ICET_DIAGNOSTIC_LEVEL");
    {
        IceTBitField mask = 0;
        IceTInt as_int = 0;
        icetDiagnostics(0x0107); /* ALL_NODES | DEBUG */
        icetGetBitFieldv(ICET_DIAGNOSTIC_LEVEL, &mask);
        icetGetIntegerv(ICET_DIAGNOSTIC_LEVEL, &as_int);
        TH_CHECK_INT(mask, 0x0107);
        TH_CHECK_INT(as_int, 0x0107);
        TH_CHECK_NO_ICET_ERROR();
        icetDiagnostics(ICET_DIAG_OFF);
    }
    th_config_end();

    icetDestroyContext(context);
}

static void printing(void)
{
    char text[2048];
    char expected[64];
    IceTContext context = icetCreateContext(th_comm());
    int rank = th_rank();

    th_config("diagnostics: ALL_NODES|WARNINGS prints warnings on all ranks");
    icetDiagnostics(0x0103);
    capture_begin();
    icetRaiseWarning(ICET_INVALID_VALUE, "value %d", 42);
    capture_end(text, sizeof(text));
    snprintf(expected, sizeof(expected), "ICET,%d:WARNING: ", rank);
    TH_CHECK(strncmp(text, expected, strlen(expected)) == 0,
             "printed \"%s\", expected prefix \"%s\"", text, expected);
    /* Debug builds put file:line between prefix and message. */
    TH_CHECK(strstr(text, "value 42\n") != NULL
             && strchr(text, '\n') == text + strlen(text) - 1,
             "printed \"%s\", expected one line ending in \"value 42\"", text);
    TH_CHECK_INT(icetGetError(), ICET_INVALID_VALUE);
    th_config_end();

    th_config("diagnostics: ALL_NODES|WARNINGS does not print debug");
    capture_begin();
    icetRaiseDiagnostic(ICET_NO_ERROR, ICET_DIAG_DEBUG, __FILE__, __LINE__,
                        "hidden");
    capture_end(text, sizeof(text));
    TH_CHECK(text[0] == '\0', "debug printed: \"%s\"", text);
    th_config_end();

    th_config("diagnostics: ALL_NODES|DEBUG prints debug lines");
    icetDiagnostics(0x0107);
    capture_begin();
    icetRaiseDiagnostic(ICET_NO_ERROR, ICET_DIAG_DEBUG, __FILE__, __LINE__,
                        "shown");
    capture_end(text, sizeof(text));
    snprintf(expected, sizeof(expected), "ICET,%d:DEBUG: ", rank);
    TH_CHECK(strncmp(text, expected, strlen(expected)) == 0
             && strstr(text, "shown\n") != NULL,
             "printed \"%s\", expected \"%s...shown\"", text, expected);
    th_config_end();

    th_config("diagnostics: ERRORS without ALL_NODES prints on rank 0 only");
    icetDiagnostics(ICET_DIAG_ERRORS);
    capture_begin();
    icetRaiseWarning(ICET_INVALID_VALUE, "warning below the level");
    icetRaiseError(ICET_INVALID_ENUM, "error %s", "text");
    capture_end(text, sizeof(text));
    if (rank == 0) {
        TH_CHECK(strncmp(text, "ICET:ERROR: ", 12) == 0
                 && strstr(text, "error text\n") != NULL
                 && strstr(text, "WARNING") == NULL,
                 "rank 0 printed \"%s\"", text);
    } else {
        TH_CHECK(text[0] == '\0', "rank %d printed \"%s\"", rank, text);
    }
    TH_CHECK_INT(icetGetError(), ICET_INVALID_ENUM);
    th_config_end();

    th_config("diagnostics: DIAG_OFF prints nothing but still records");
    icetDiagnostics(ICET_DIAG_OFF);
    capture_begin();
    icetRaiseError(ICET_OUT_OF_MEMORY, "silent");
    capture_end(text, sizeof(text));
    TH_CHECK(text[0] == '\0', "printed \"%s\"", text);
    TH_CHECK_INT(icetGetError(), ICET_OUT_OF_MEMORY);
    th_config_end();

    icetDestroyContext(context);

    th_config("diagnostics: without a context nothing crashes, rank is '?'");
    TH_CHECK(icetGetContext() == NULL, "a context is still current");
    capture_begin();
    icetRaiseWarning(ICET_INVALID_OPERATION, "no context %d", 5);
    capture_end(text, sizeof(text));
    TH_CHECK(strncmp(text, "ICET,?:WARNING: ", 16) == 0
             && strstr(text, "no context 5\n") != NULL,
             "printed \"%s\"", text);
    TH_CHECK_INT(icetGetError(), ICET_INVALID_OPERATION);
    /* icetDiagnostics without a context silences context-less messages. */
    icetDiagnostics(ICET_DIAG_OFF);
    capture_begin();
    icetRaiseError(ICET_INVALID_VALUE, "silenced");
    capture_end(text, sizeof(text));
    TH_CHECK(text[0] == '\0', "printed \"%s\"", text);
    TH_CHECK_INT(icetGetError(), ICET_INVALID_VALUE);
    icetDiagnostics(0x0103);
    th_config_end();
}

int t_diagnostics(void)
{
    precedence();
    printing();
    return 0;
}
