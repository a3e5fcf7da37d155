/* The FMI 2.0 logger callback is variadic (printf-style), which Rust cannot define.
 * This shim formats the message with vsnprintf and hands the text to a non-variadic Rust
 * function. NULL instance name, category or message are passed through as NULL; Rust
 * substitutes placeholders. Any status value is passed through unchanged. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Status;

void runner_fmu_log_message(fmi2ComponentEnvironment env, fmi2String instance, int status,
                            fmi2String category, const char *text);

void runner_fmu_logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                       fmi2String category, fmi2String message, ...) {
    char stack_buf[1024];
    if (message == NULL) {
        runner_fmu_log_message(env, instance, status, category, NULL);
        return;
    }
    va_list args;
    va_start(args, message);
    int needed = vsnprintf(stack_buf, sizeof stack_buf, message, args);
    va_end(args);
    if (needed < 0) {
        runner_fmu_log_message(env, instance, status, category, message);
        return;
    }
    if ((size_t)needed < sizeof stack_buf) {
        runner_fmu_log_message(env, instance, status, category, stack_buf);
        return;
    }
    char *heap_buf = malloc((size_t)needed + 1);
    if (heap_buf == NULL) {
        runner_fmu_log_message(env, instance, status, category, stack_buf);
        return;
    }
    va_start(args, message);
    vsnprintf(heap_buf, (size_t)needed + 1, message, args);
    va_end(args);
    runner_fmu_log_message(env, instance, status, category, heap_buf);
    free(heap_buf);
}
