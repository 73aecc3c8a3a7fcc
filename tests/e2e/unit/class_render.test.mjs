// The student page's half of the class render switch (web_client/js/class-render.js), in Node
// alone: which mode a "class" message's `render` puts the page in, and when the student's own
// choice wins.

import { test } from 'node:test';
import assert from 'node:assert/strict';

const { ClassRender } = await import(new URL('../../../web_client/js/class-render.js', import.meta.url).href);

/** The render modes as class-render.js sees them: what it was told, in order. */
function fakeModes() {
  const calls = [];
  return { calls, set: async (mode) => calls.push(`set ${mode}`), showClassSetting: (s) => calls.push(`follow ${s}`) };
}
const at = (search) => ({ search });

test('class render: browser and auto draw in the browser, server goes back; repeats change nothing', () => {
  const modes = fakeModes();
  const r = new ClassRender({ modes, location: at('?room=p-01') });
  r.set('browser');
  assert.deepEqual(modes.calls, ['follow browser', 'set browser']);
  r.set('browser');  // a lock or a spotlight changed, not the setting
  assert.equal(modes.calls.length, 2);
  r.set('auto');
  r.set('server');
  assert.deepEqual(modes.calls.slice(2), ['follow auto', 'set browser', 'follow null', 'set server']);
  r.set(undefined);  // a server from before the field: as "server"
  assert.equal(modes.calls.length, 6);
});

test('class render: the student’s own choice wins until the setting changes again', () => {
  const modes = fakeModes();
  const r = new ClassRender({ modes, location: at('') });
  r.set('browser');
  r.chose();  // the student clicked Server on their page
  assert.deepEqual(modes.calls.slice(-1), ['follow null']);
  r.set('browser');
  assert.equal(modes.calls.length, 3, 'the same setting again: the choice holds');
  r.set('server');
  assert.deepEqual(modes.calls.slice(-2), ['follow null', 'set server'], 'a new setting applies');
});

test('class render: a page opened with ?render= keeps it when it joins a class already set', () => {
  const modes = fakeModes();
  const r = new ClassRender({ modes, location: at('?room=p-01&render=compare') });
  r.set('browser');
  assert.deepEqual(modes.calls, [], 'the first message is no change of setting');
  r.set('server');
  assert.deepEqual(modes.calls, ['follow null', 'set server']);
});
