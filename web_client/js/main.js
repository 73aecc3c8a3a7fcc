// The page's wiring: builds each part of the page and connects them. The server link feeds the
// params store, the live view (JPEG frames, or frame states drawn through the render modes)
// and the status; the store feeds the side panel, the play button and the version; edits from
// the panel, the steps and the keys go back through the link.

import { ClassState } from './class-state.js';
import { Connection } from './connection.js';
import { endpoints, roomFromLocation } from './endpoints.js';
import { ExercisePanel } from './exercise-panel.js';
import { setUpFullscreen } from './fullscreen.js';
import { text } from './i18n.js';
import { LiveView } from './live-view.js';
import { MjpegView } from './mjpeg-view.js';
import { ParamsStore } from './params-store.js';
import { PlayButton } from './play-button.js';
import { Preferences } from './preferences.js';
import { RenderModes, renderModeFromLocation } from './render-modes.js';
import { RestApi } from './rest-api.js';
import { createRoomToken } from './room-token.js';
import { showRoomFooter } from './room-footer.js';
import { ServerLink } from './server-link.js';
import { ShaderPanel } from './shader-panel.js';
import { listenForShortcuts } from './shortcuts.js';
import { createSnapshot } from './snapshot.js';
import { StreamNumbers } from './stream-numbers.js';
import { StreamStatus } from './stream-status.js';
import { Toast } from './toast.js';

const $ = (sel) => document.querySelector(sel);
const ep = endpoints(window.location, roomFromLocation(window.location));
const token = createRoomToken(window.sessionStorage, ep.room);
const api = new RestApi(ep, { token: token.get });
const prefs = new Preferences(document, window.localStorage, navigator.language);
const lang = () => prefs.lang;
const store = new ParamsStore();
const toast = new Toast($('#toast'), lang);
const status = new StreamStatus(document, lang);
const numbers = new StreamNumbers(document);

const teacher = new ClassState(document, { room: ep.room, location: window.location, storage: window.sessionStorage, prefs });
const view = new LiveView($('#view'), $('#stage .view-wrap'), (frame) => {
  numbers.frameDrawn(frame);
  status.showedPicture();
});
const link = new ServerLink({
  connection: new Connection(ep.websocket),
  api,
  store,
  token: token.get,
  view,
  mjpeg: new MjpegView($('#view-mjpeg'), ep.mjpeg),
  onStatus: (conn, retryAt) => status.set(conn, retryAt),
  onOpen: () => numbers.resetLatency(),
  onPicture: (width, height) => {
    numbers.showedPicture(width, height);
    status.showedPicture();
  },
  onServerStats: (stats) => numbers.setServerStats(stats),
  onError: (message, path) => toast.show(message, path),
  onAuthRefused: () => toast.show(text('token.refused', prefs.lang)),
  onAcknowledged: (version, sentAt) => numbers.acknowledged(version, sentAt),
  onState: (state) => modes.push(state),
  onViewRefused: (why) => modes.refused(why),
  onClass: (msg) => { teacher.set(msg); modes.followClass(msg.render); },
});
const modes = new RenderModes(document, {
  ep, schema: () => api.schema(), store, shader: link.shader, view, link, lang, location: window.location,
  onFallback: (message) => toast.show(message, '', 'error.render'),
  onDrawTime: (ms) => numbers.setDrawTime(ms),
});
const edit = (patch) => link.edit(patch);

const panel = new ExercisePanel(document, {
  loadSchema: () => api.schema(),
  params: () => store.params,
  unconfirmed: () => link.unconfirmedPaths(),
  edit,
  lang,
  onLoaded: () => (store.params ? showParams() : link.fetchParams()),
});
const play = new PlayButton(document, { params: () => store.params, edit, lang });
function showParams() {
  panel.show();
  play.update();
  numbers.showVersion(store.version);
}
store.onChange(showParams);
prefs.onLanguage((language) => {
  panel.setLanguage(language);
  status.render();
  play.update();
  modes.render();
});

const snapshot = createSnapshot({
  room: ep.room,
  current: async () => (await view.renderedPicture()) ?? link.latestFrame(),
  fetchFrame: () => api.frame(),
  onError: (message) => toast.show(message),
});
const toggleFullscreen = setUpFullscreen(document, $('#btn-fullscreen'), $('#stage'));
$('#btn-snapshot').addEventListener('click', snapshot);
listenForShortcuts(document, (target) => target === view.canvas || target.id === 'stage',
  { fullscreen: toggleFullscreen, snapshot, play: () => play.toggle() });
showRoomFooter(document, { room: ep.room, href: window.location.href, token, onToken: () => link.sendAuth() });
document.addEventListener('visibilitychange', () => {
  if (document.visibilityState === 'visible') link.retryNow();
});

function renderNumbers() {
  numbers.render(link.live);
  status.tick();
}
prefs.apply();
panel.load();
link.start();
new ShaderPanel(document, { ep, token: token.get, link, prefs, storage: window.localStorage }).start();
modes.set(renderModeFromLocation(window.location));
setInterval(renderNumbers, 500);
renderNumbers();
