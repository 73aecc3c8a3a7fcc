// A protected room's token: typed once per tab and kept in sessionStorage (never in a URL), so
// that a reload stays authorised while another tab or a shared link does not.

import { safeGet, safeSet } from './i18n.js';

/** {get, set} for the token of one room; '' when none was typed. */
export function createRoomToken(storage, room) {
  const key = `litstream.token.${room}`;
  return {
    get: () => safeGet(storage, key) ?? '',
    set: (token) => safeSet(storage, key, String(token).trim()),
  };
}
