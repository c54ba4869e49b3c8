<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>MainWindow</name>
    <message>
        <location filename="../app/widgets/main_window.py" line="117"/>
        <source>&amp;Open…</source>
        <translation>Ö&amp;ffnen…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="118"/>
        <source>Open a puppet file, or a mesh to make a new puppet from it</source>
        <translation>Eine Puppendatei öffnen oder ein Mesh, aus dem eine neue Puppe wird</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="121"/>
        <source>&amp;Save</source>
        <translation>&amp;Speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="121"/>
        <source>Save the puppet with its rig</source>
        <translation>Die Puppe mit ihrem Rig speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="124"/>
        <source>Save &amp;As…</source>
        <translation>Speichern &amp;unter…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="124"/>
        <source>Save the puppet under a new name</source>
        <translation>Die Puppe unter neuem Namen speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="127"/>
        <source>&amp;Clear List</source>
        <translation>Liste &amp;leeren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="127"/>
        <source>Forget the recent files</source>
        <translation>Die zuletzt geöffneten Dateien vergessen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="130"/>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="130"/>
        <source>Close the studio</source>
        <translation>Das Studio schließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="134"/>
        <source>&amp;Frame All</source>
        <translation>&amp;Alles zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="135"/>
        <source>Move the camera so the whole puppet is in view</source>
        <translation>Die Kamera so bewegen, dass die ganze Puppe zu sehen ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="138"/>
        <source>&amp;About Puppet Studio</source>
        <translation>Ü&amp;ber Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="139"/>
        <source>Version and OpenGL information</source>
        <translation>Version und OpenGL-Informationen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="144"/>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="146"/>
        <source>Open, save and recent puppets</source>
        <translation>Öffnen, Speichern und zuletzt verwendete Puppen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="148"/>
        <source>Open &amp;Recent</source>
        <translation>&amp;Zuletzt geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="151"/>
        <source>Open one of the last puppets</source>
        <translation>Eine der letzten Puppen öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="159"/>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="161"/>
        <source>Camera and display</source>
        <translation>Kamera und Darstellung</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="163"/>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="165"/>
        <source>About the studio</source>
        <translation>Über das Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="179"/>
        <source>The file the puppet was opened from</source>
        <translation>Die Datei, aus der die Puppe geöffnet wurde</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="183"/>
        <source>Hull vertices, inner-layer points and bones of the puppet</source>
        <translation>Hüllenpunkte, Punkte der inneren Schicht und Knochen der Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="232"/>
        <source>This puppet has no hull (rig only): the 3D view stays empty.</source>
        <translation>Diese Puppe hat keine Hülle (nur ein Rig): die 3D-Ansicht bleibt leer.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="252"/>
        <source>Untitled</source>
        <translation>Unbenannt</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="255"/>
        <source>{0}[*] — Puppet Studio</source>
        <translation>{0}[*] — Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="258"/>
        <source>No file</source>
        <translation>Keine Datei</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="260"/>
        <source>{0} (new puppet, not saved yet)</source>
        <translation>{0} (neue Puppe, noch nicht gespeichert)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="269"/>
        <source>{0} vertices · {1} inner points · {2} bones</source>
        <translation>{0} Punkte · {1} innere Punkte · {2} Knochen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="283"/>
        <source>Cannot open puppet</source>
        <translation>Puppe kann nicht geöffnet werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="289"/>
        <source>Opened {0}</source>
        <translation>{0} geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="295"/>
        <source>Opening {0}</source>
        <translation>{0} wird geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="296"/>
        <source>Opening {0}…</source>
        <translation>{0} wird geöffnet…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="317"/>
        <source>The file {0} could not be used.</source>
        <translation>Die Datei {0} konnte nicht verwendet werden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="320"/>
        <source>Line {0}: {1}</source>
        <translation>Zeile {0}: {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="328"/>
        <source>Puppets and meshes ({0})</source>
        <translation>Puppen und Meshes ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="329"/>
        <location filename="../app/widgets/main_window.py" line="349"/>
        <source>Puppets (*.xml)</source>
        <translation>Puppen (*.xml)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="330"/>
        <source>Meshes ({0})</source>
        <translation>Meshes ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="331"/>
        <source>All files (*)</source>
        <translation>Alle Dateien (*)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="334"/>
        <source>Open Puppet</source>
        <translation>Puppe öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="349"/>
        <source>Save Puppet As</source>
        <translation>Puppe speichern unter</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="366"/>
        <location filename="../app/widgets/main_window.py" line="370"/>
        <source>Cannot save puppet</source>
        <translation>Puppe kann nicht gespeichert werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="378"/>
        <source>Saved {0}</source>
        <translation>{0} gespeichert</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="386"/>
        <source>Unsaved changes</source>
        <translation>Ungespeicherte Änderungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="387"/>
        <source>{0} has unsaved changes. Save them first?</source>
        <translation>{0} hat ungespeicherte Änderungen. Zuerst speichern?</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="409"/>
        <source>Removed from the recent files because they no longer exist: {0}</source>
        <translation>Aus den zuletzt geöffneten Dateien entfernt, weil sie nicht mehr existieren: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="422"/>
        <source>Open {0}</source>
        <translation>{0} öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="427"/>
        <source>No recent files</source>
        <translation>Keine zuletzt geöffneten Dateien</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="430"/>
        <location filename="../app/widgets/main_window.py" line="431"/>
        <source>Files you open or save appear here</source>
        <translation>Dateien, die Sie öffnen oder speichern, erscheinen hier</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="478"/>
        <source>OpenGL 3.3 core view</source>
        <translation>OpenGL-3.3-Core-Ansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="480"/>
        <source>About Puppet Studio</source>
        <translation>Über Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="481"/>
        <source>&lt;b&gt;Puppet Studio&lt;/b&gt; {0}&lt;br&gt;&lt;br&gt;Rig any 3D puppet model and perform it live with the mouse or a data glove, with a physical skin.&lt;br&gt;&lt;br&gt;After D. Bierwirth, Bauhaus-Universität Weimar, 2008.&lt;br&gt;&lt;br&gt;Qt {1} · {2}</source>
        <translation>&lt;b&gt;Puppet Studio&lt;/b&gt; {0}&lt;br&gt;&lt;br&gt;Jedes 3D-Puppenmodell riggen und live mit der Maus oder einem Datenhandschuh spielen, mit physikalischer Haut.&lt;br&gt;&lt;br&gt;Nach D. Bierwirth, Bauhaus-Universität Weimar, 2008.&lt;br&gt;&lt;br&gt;Qt {1} · {2}</translation>
    </message>
</context>
<context>
    <name>PuppetViewport</name>
    <message>
        <location filename="../app/widgets/viewport.py" line="138"/>
        <source>Drag to orbit, Shift+drag or middle-drag to pan, wheel or right-drag to zoom, F to frame all</source>
        <translation>Ziehen zum Drehen, Umschalt+Ziehen oder Mitteltaste zum Verschieben, Mausrad oder Rechtsziehen zum Zoomen, F zeigt alles</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="142"/>
        <source>3D view: drag to orbit, Shift+drag to pan, wheel to zoom, F frames all</source>
        <translation>3D-Ansicht: Ziehen dreht, Umschalt+Ziehen verschiebt, Mausrad zoomt, F zeigt alles</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="253"/>
        <source>No OpenGL context could be created for the 3D view.</source>
        <translation>Für die 3D-Ansicht konnte kein OpenGL-Kontext erzeugt werden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="262"/>
        <source>The 3D view needs OpenGL 3.3; this system offers {0}.{1}.</source>
        <translation>Die 3D-Ansicht braucht OpenGL 3.3; dieses System bietet {0}.{1}.</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="272"/>
        <source>The 3D view cannot start: {0}</source>
        <translation>Die 3D-Ansicht kann nicht starten: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="327"/>
        <source>The 3D view stopped drawing: {0}</source>
        <translation>Die 3D-Ansicht zeichnet nicht mehr: {0}</translation>
    </message>
</context>
<context>
    <name>ViewportPanel</name>
    <message>
        <location filename="../app/widgets/viewport.py" line="472"/>
        <source>The 3D view is unavailable on this system</source>
        <translation>Die 3D-Ansicht ist auf diesem System nicht verfügbar</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="489"/>
        <source>No 3D view

{0}

The puppet can still be opened, edited and saved.</source>
        <translation>Keine 3D-Ansicht

{0}

Die Puppe kann trotzdem geöffnet, bearbeitet und gespeichert werden.</translation>
    </message>
</context>
</TS>
