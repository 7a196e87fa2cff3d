/* The fmi2CallbackLogger of the FMU importer of fmu-check: formats the printf-like
 * message and passes the text to Rust (fmu_check_log_sink). */
#include <stdarg.h>
#include <stdio.h>

void fmu_check_log_sink(void *env, const char *instance, int status, const char *category, const char *message);

void fmu_check_logger(void *env, const char *instance, int status, const char *category, const char *format, ...) {
    char buffer[8192];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format ? format : "", args);
    va_end(args);
    fmu_check_log_sink(env, instance, status, category, buffer);
}
