// The page's link to its room on the server: the WebSocket (frames or frame states, params,
// stats, patches, who renders) while it gets through, else the MJPEG stream with params polled
// and patched over REST. DOM-free: the socket, the REST calls and both views come in from outside.

import { FromServer, authMessage, paramsMessage, viewMessage } from './messages.js';
import { PatchSender } from './patch-sender.js';
import { RoomShader } from './room-shader.js';

const POLL_MS = 2000;  // how often params are read over REST while on MJPEG
// A "view" message unanswered this long is sent again: like any message it may have been
// dropped by the server's message rate limit (--patch-rate), with no notice within a burst.
const VIEW_RETRY_MS = 2000;

export class ServerLink {
  /**
   * @param {object} o
   * @param {import('./connection.js').Connection} o.connection  the room's WebSocket
   * @param {import('./rest-api.js').RestApi} o.api
   * @param {import('./params-store.js').ParamsStore} o.store  where received params go
   * @param {() => string} o.token  the room's token, sent as the "auth" message
   * @param {{push(blob, meta), reset(), show(on: boolean), last: {blob, meta}}} o.view  shows the
   *        WebSocket frames
   * @param {{start(handlers), stop()}} o.mjpeg  shows the MJPEG stream
   * @param {(conn: string, retryAt: number) => void} o.onStatus  'connecting' | 'live' |
   *        'reconnecting' | 'waiting' (retryAt: when the next attempt starts) | 'mjpeg' | 'offline'
   * @param {() => void} [o.onOpen]  the WebSocket (re)opened
   * @param {(width: number, height: number) => void} [o.onPicture]  an MJPEG picture showed
   * @param {(stats: object) => void} [o.onServerStats]
   * @param {(message: string, path?: string) => void} [o.onError]  the server refused a change
   * @param {() => void} [o.onAuthRefused]
   * @param {(version: number, sentAt: number) => void} [o.onAcknowledged]  a patch took effect
   * @param {(detail: {buffer?: ArrayBuffer, json?: object, bytes: number}) => void} [o.onState]  a frame state
   * @param {(message: {render: string, format?: string}) => void} [o.onView]  the server applied a "view"
   * @param {(why: string) => void} [o.onViewRefused]  browser rendering cannot be had over this link
   * @param {(message: {locked: boolean, spotlight: string|null, render: string}) => void} [o.onClass]
   *        the teacher locked or unlocked the room, began or ended a spotlight, or set who draws
   * @param {object} [o.senderOptions]  passed to PatchSender (tests: schedule, now)
   * @param {number} [o.viewRetryMs]  how long a "view" message waits for its answer before it goes again
   */
  constructor({
    connection, api, store, token, view, mjpeg, onStatus, onOpen = () => {}, onPicture = () => {},
    onServerStats = () => {}, onError = () => {}, onAuthRefused = () => {}, onAcknowledged = () => {},
    onState = () => {}, onView = () => {}, onViewRefused = () => {}, onClass = () => {}, senderOptions = {}, viewRetryMs = VIEW_RETRY_MS,
  }) {
    Object.assign(this, { connection, api, store, token, view, mjpeg });
    // The room's shader as last heard: "shader" messages, or GET …/shader when first asked for.
    this.shader = new RoomShader(() => api.shader());
    this.on = {
      status: onStatus, open: onOpen, picture: onPicture, serverStats: onServerStats, error: onError,
      authRefused: onAuthRefused, state: onState, view: onView, viewRefused: onViewRefused, class: onClass,
    };
    this.render = 'server';    // who draws: 'server' (JPEG frames) or 'browser' (frame states)
    this.viewPending = false;  // a "view" message sent, its answer not yet in
    this.viewTimer = 0;
    this.viewRetryMs = viewRetryMs;
    this.mode = 'ws';          // 'ws' | 'mjpeg'
    this.conn = 'connecting';  // what was last reported to onStatus
    this.pollTimer = 0;
    this.sender = new PatchSender({
      ...senderOptions,
      send: (patch) => this.sendPatch(patch),
      current: () => this.store.params,
      onAcknowledged: (version, sentAt) => { if (Number.isFinite(version)) onAcknowledged(version, sentAt); },
    });
    connection.addEventListener('state', (event) => this.onSocketState(event.detail));
    connection.addEventListener('message', (event) => this.onSocketMessage(event.detail));
    connection.addEventListener('frame', (event) => this.view.push(event.detail.blob, event.detail.meta));
    connection.addEventListener('framestate', (event) => this.on.state(event.detail));
  }

  /** Asks the server for JPEG frames ('server') or frame states ('browser'); kept across reconnects. */
  setRender(render) {
    this.render = render === 'browser' ? 'browser' : 'server';
    if (this.mode === 'mjpeg' && this.render === 'browser') {
      this.on.viewRefused('mjpeg');
      return;
    }
    this.sendView();
  }

  sendView() {
    clearTimeout(this.viewTimer);
    this.viewPending = this.connection.send(viewMessage(this.render));
    if (this.viewPending) this.viewTimer = setTimeout(() => { if (this.viewPending) this.sendView(); }, this.viewRetryMs);
  }

  viewSettled() {
    this.viewPending = false;
    clearTimeout(this.viewTimer);
  }

  /** True while the WebSocket is open and frames arrive on it (the page's own numbers apply). */
  get live() {
    return this.mode === 'ws' && this.conn === 'live';
  }

  /** The picture on screen for a snapshot: the last WebSocket frame, none while on MJPEG. */
  latestFrame() {
    const { blob, meta } = this.view.last;
    return { blob: this.mode === 'ws' ? blob : null, version: meta?.version };
  }

  start() {
    this.setConn('connecting');
    if (this.connection.supported) this.connection.start();
    else this.fetchParams().then(() => this.startMjpeg());
  }

  /** Queues a change to the room's params; coalesced, sent when the link allows. */
  edit(patch) {
    this.sender.queue(patch);
  }

  /** Paths with a local value the server has not confirmed yet. */
  unconfirmedPaths() {
    return this.sender.unconfirmedPaths();
  }

  /** Sends the room's token (if any); before any patch, since messages arrive in order. */
  sendAuth() {
    const token = this.token();
    if (token) this.connection.send(authMessage(token));
  }

  /** Stops waiting for the next reconnect attempt (e.g. the tab became visible again). */
  retryNow() {
    this.connection.retryNow();
  }

  /** Reads the params over REST; true when the server answered. */
  async fetchParams() {
    const answer = await this.api.params();
    if (!answer) return false;
    // A WebSocket broadcast is newer than (or as new as) anything polled over HTTP.
    if (this.mode === 'mjpeg' || !this.store.params) this.store.set(answer.doc, answer.version);
    return true;
  }

  setConn(conn, retryAt = 0) {
    this.conn = conn;
    this.on.status(conn, retryAt);
  }

  async onSocketState({ state, retryAt, failedOpens, everOpened }) {
    if (state === 'open') {
      this.stopMjpeg();
      this.view.reset();
      this.on.open();
      this.setConn('live');
      this.sendAuth();
      if (this.render !== 'server') this.sendView();  // a new connection starts with JPEG frames
      this.sender.flush();
    } else if (state === 'connecting') {
      if (this.mode !== 'mjpeg') this.setConn(this.conn === 'live' || this.conn === 'waiting' ? 'reconnecting' : 'connecting');
    } else if (state === 'waiting') {
      this.sender.onDisconnect();
      this.viewSettled();  // asked again on the next connection
      if (this.mode === 'mjpeg') return;
      this.setConn('waiting', retryAt);
      // WebSockets that never open while HTTP answers (a proxy that drops upgrades): MJPEG.
      if (!everOpened && failedOpens >= 2 && await this.fetchParams()) this.startMjpeg();
    }
  }

  onSocketMessage(msg) {
    if (!msg || typeof msg !== 'object') return;
    if (msg.type === FromServer.params) {
      const version = Number(msg.version);
      if (!msg.params || typeof msg.params !== 'object') return;
      // The sender first: a broadcast that answers its patch frees those controls to follow.
      this.sender.onParams(version, msg.params);
      this.store.set(msg.params, version);
    } else if (msg.type === FromServer.stats) {
      this.on.serverStats(msg);
    } else if (msg.type === FromServer.class) {
      this.on.class(msg);
    } else if (msg.type === FromServer.shader) {
      this.shader.set(msg);
    } else if (msg.type === FromServer.auth) {
      if (!msg.ok) this.on.authRefused();
    } else if (msg.type === FromServer.view) {
      if (msg.render === this.render) this.viewSettled();  // else the answer to an earlier switch
      this.on.view(msg);
    } else if (msg.type === FromServer.error && this.viewPending && ['/type', '/render', '/format'].includes(msg.path)) {
      this.viewSettled();  // a server that cannot send frame states
      this.on.viewRefused(String(msg.error ?? ''));
    } else if (msg.type === FromServer.error && Array.isArray(msg.errors)) {
      // A refused shader, with its errors at the student's lines: the Shader panel shows them.
    } else if (msg.type === FromServer.error && msg.retry_after_ms !== undefined) {
      this.sender.onRateLimited(msg.retry_after_ms);  // not the user's mistake: no message, a retry
    } else if (msg.type === FromServer.error) {
      this.on.error(msg.error, msg.path);
      this.sender.onError();
    }
  }

  sendPatch(patch) {
    if (this.connection.state === 'open') return this.connection.send(paramsMessage(patch));
    if (this.mode !== 'mjpeg') return false;
    this.restPatch(patch);
    return true;
  }

  async restPatch(patch) {
    let answer;
    try {
      answer = await this.api.patch(patch);
    } catch {
      this.sender.onError();
      return;
    }
    if (answer.outcome === 'rate-limited') {  // sent again when the server allows
      this.sender.onRateLimited(answer.retryAfterMs);
    } else if (answer.outcome === 'refused') {
      this.on.error(answer.error, answer.path);
      this.sender.onError();
    } else {
      this.store.set(answer.doc, answer.version);
      this.sender.onParams(answer.version, answer.doc);
    }
  }

  startMjpeg() {
    if (this.mode === 'mjpeg') return;
    this.mode = 'mjpeg';
    this.mjpeg.start({
      shown: (width, height) => { this.on.picture(width, height); this.setConn('mjpeg'); },
      failed: () => this.setConn('offline'),
    });
    this.view.show(false);
    this.setConn('mjpeg');
    this.viewSettled();
    if (this.render !== 'server') this.on.viewRefused('mjpeg');
    clearInterval(this.pollTimer);
    this.pollTimer = setInterval(() => this.fetchParams(), POLL_MS);
    this.sender.flush();
  }

  stopMjpeg() {
    if (this.mode !== 'mjpeg') return;
    this.mode = 'ws';
    clearInterval(this.pollTimer);
    this.mjpeg.stop();
    this.view.show(true);
  }
}
