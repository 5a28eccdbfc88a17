/* IceTDevContext.h - the current context's state and communicator. */

#ifndef ICET_DEV_CONTEXT_H
#define ICET_DEV_CONTEXT_H

#include <IceT.h>
#include <IceTDevState.h>

#ifdef __cplusplus
extern "C" {
#endif

ICET_EXPORT IceTState icetGetState(void);
ICET_EXPORT IceTCommunicator icetGetCommunicator(void);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_CONTEXT_H */
